#pragma once

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket/teardown.hpp>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace usar::bridge {

/// A write-coalescing stream layer under Beast's websocket::stream.
///
/// Beast writes each WebSocket message with its own system call; the bridge
/// sends one message per DDS sample, so 100 robots at 10 Hz to 5 clients were
/// ~10,000 sendmsg calls (and as many wake-ups of the clients) a second, and a
/// burst of samples queued behind them for tens of milliseconds. Here a write
/// copies its bytes into a buffer and completes at once; the buffer goes to the
/// socket in one write when the owner calls flush() (its outbound queue is
/// empty) or when it reaches `limit` bytes. No timer, no added delay: the first
/// message after a quiet spell is flushed at once, and the messages that
/// arrive while a write is in flight leave together in the next one.
///
/// Back-pressure is kept: while the buffer is full and a write is in flight, a
/// new write waits for it, so the owner's bounded queue fills and drops frames
/// for a slow client exactly as without this layer.
///
/// Single-threaded: use it only from its executor (the server's I/O thread).
/// The bytes on the wire are exactly Beast's; only their grouping into system
/// calls changes, so Beast's own control frames (pong, close) stay ordered.
template <class NextLayer>
class CoalescingStream {
 public:
  using next_layer_type = NextLayer;
  using executor_type = typename NextLayer::executor_type;

  template <class Arg>
  explicit CoalescingStream(Arg&& arg) : next_(std::forward<Arg>(arg)), st_(std::make_shared<State>()) {
    st_->next = &next_;
  }
  ~CoalescingStream() { st_->next = nullptr; }
  CoalescingStream(const CoalescingStream&) = delete;
  CoalescingStream& operator=(const CoalescingStream&) = delete;

  executor_type get_executor() noexcept { return next_.get_executor(); }
  NextLayer& next_layer() noexcept { return next_; }
  const NextLayer& next_layer() const noexcept { return next_; }

  /// Bytes buffered before a write is started without waiting for flush().
  void set_limit(std::size_t bytes) { st_->limit = bytes; }
  /// Sends whatever is buffered (now, or as soon as the write in flight ends).
  void flush() { State::flush(st_); }
  /// Bytes accepted and not yet handed to the socket (for tests).
  std::size_t buffered() const { return st_->pending.size(); }

  template <class MutableBufferSequence, class ReadHandler>
  auto async_read_some(const MutableBufferSequence& buffers, ReadHandler&& handler) {
    return next_.async_read_some(buffers, std::forward<ReadHandler>(handler));
  }

  template <class ConstBufferSequence, class WriteHandler>
  auto async_write_some(const ConstBufferSequence& buffers, WriteHandler&& handler) {
    return boost::asio::async_initiate<WriteHandler, void(boost::system::error_code, std::size_t)>(
        [st = st_](auto&& h, const ConstBufferSequence& b) {
          State::write(st, b, std::forward<decltype(h)>(h));
        },
        handler, buffers);
  }

 private:
  struct State {
    NextLayer* next = nullptr;  ///< null once the stream is gone (a late completion must not touch it)
    std::size_t limit = 64 * 1024;
    std::vector<char> pending;  ///< accepted, not yet written
    std::vector<char> sending;  ///< being written
    bool flushing = false;
    bool flush_requested = false;
    boost::system::error_code failed;
    boost::beast::saved_handler waiting;  ///< a write held back while the buffer is full

    template <class Buffers, class Handler>
    static void write(const std::shared_ptr<State>& st, const Buffers& b, Handler&& h) {
      if (!st->next) return;  // the stream is being destroyed; the handler is dropped with it
      auto ex = boost::asio::get_associated_executor(h, st->next->get_executor());
      if (st->failed) {
        boost::asio::post(ex, boost::beast::bind_front_handler(std::forward<Handler>(h), st->failed, std::size_t{0}));
        return;
      }
      if (st->pending.size() >= st->limit) {
        // Full: wait for the write in flight (there is one: a full buffer always starts one).
        st->waiting.emplace([st, b, h = std::forward<Handler>(h)]() mutable { write(st, b, std::move(h)); });
        return;
      }
      const std::size_t n = boost::asio::buffer_size(b);
      const std::size_t at = st->pending.size();
      st->pending.resize(at + n);
      boost::asio::buffer_copy(boost::asio::buffer(st->pending.data() + at, n), b);
      if (st->pending.size() >= st->limit) flush(st);
      boost::asio::post(ex, boost::beast::bind_front_handler(std::forward<Handler>(h), boost::system::error_code{}, n));
    }

    static void flush(const std::shared_ptr<State>& st) {
      if (st->flushing) {
        st->flush_requested = true;
        return;
      }
      if (st->pending.empty() || st->failed || !st->next) return;
      st->flush_requested = false;
      st->sending.swap(st->pending);
      st->flushing = true;
      boost::asio::async_write(*st->next, boost::asio::buffer(st->sending),
                               [st](boost::system::error_code ec, std::size_t) {
                                 st->flushing = false;
                                 st->sending.clear();
                                 if (ec) st->failed = ec;
                                 if (st->flush_requested || st->pending.size() >= st->limit) flush(st);
                                 if (st->waiting.has_value()) st->waiting.invoke();  // room now (or the error)
                               });
    }
  };

  NextLayer next_;
  std::shared_ptr<State> st_;
};

template <class NextLayer>
void teardown(boost::beast::role_type role, CoalescingStream<NextLayer>& s, boost::system::error_code& ec) {
  using boost::beast::websocket::teardown;
  teardown(role, s.next_layer(), ec);
}

template <class NextLayer, class TeardownHandler>
void async_teardown(boost::beast::role_type role, CoalescingStream<NextLayer>& s, TeardownHandler&& handler) {
  s.flush();
  using boost::beast::websocket::async_teardown;
  async_teardown(role, s.next_layer(), std::forward<TeardownHandler>(handler));
}

}  // namespace usar::bridge
