// The bridge's network layer on loopback sockets: the write-coalescing stream
// under Beast (bytes intact and in order, one socket write per flush, writes
// held back while the buffer is full) and the WebSocket server end to end
// (every message of a fast burst delivered once, in order, to every client), and the
// handshake's authentication.
#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <atomic>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "hmi_bridge/server/coalescing_stream.h"
#include "hmi_bridge/server/ws_server.h"

namespace usar::bridge {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

/// A next layer that counts the writes that reach the socket.
class CountingStream {
 public:
  using executor_type = tcp::socket::executor_type;
  explicit CountingStream(tcp::socket s) : s_(std::move(s)) {}
  executor_type get_executor() { return s_.get_executor(); }
  template <class B, class H>
  auto async_read_some(const B& b, H&& h) {
    return s_.async_read_some(b, std::forward<H>(h));
  }
  template <class B, class H>
  auto async_write_some(const B& b, H&& h) {
    ++writes;
    return s_.async_write_some(b, std::forward<H>(h));
  }
  tcp::socket& socket() { return s_; }
  int writes = 0;

 private:
  tcp::socket s_;
};

struct SocketPair {
  net::io_context ioc;
  tcp::socket server{ioc}, client{ioc};
  SocketPair() {
    tcp::acceptor acc(ioc, tcp::endpoint(net::ip::make_address("127.0.0.1"), 0));
    client.connect(acc.local_endpoint());
    acc.accept(server);
  }
};

std::string read_exactly(tcp::socket& s, std::size_t n) {
  std::string out(n, '\0');
  net::read(s, net::buffer(out));
  return out;
}

TEST(CoalescingStream, BuffersWritesUntilFlushedThenSendsThemInOneWriteInOrder) {
  SocketPair p;
  CoalescingStream<CountingStream> s(std::move(p.server));
  std::string expected;
  int completed = 0;
  for (int i = 0; i < 100; ++i) {
    const std::string chunk = "message " + std::to_string(i) + ";";
    expected += chunk;
    auto keep = std::make_shared<std::string>(chunk);
    net::async_write(s, net::buffer(*keep), [keep, &completed](beast::error_code ec, std::size_t n) {
      EXPECT_FALSE(ec);
      EXPECT_EQ(n, keep->size());
      ++completed;
    });
  }
  p.ioc.poll();
  EXPECT_EQ(completed, 100);  // every write completed at once ...
  EXPECT_EQ(s.next_layer().writes, 0);  // ... and nothing reached the socket yet
  EXPECT_EQ(s.buffered(), expected.size());
  s.flush();
  p.ioc.poll();
  EXPECT_EQ(s.next_layer().writes, 1);
  EXPECT_EQ(read_exactly(p.client, expected.size()), expected);
}

TEST(CoalescingStream, AFullBufferStartsAWriteAndHoldsTheNextWriterBack) {
  SocketPair p;
  CoalescingStream<CountingStream> s(std::move(p.server));
  s.set_limit(1000);
  const std::string a(1500, 'a'), b(700, 'b'), c(300, 'c');
  std::vector<char> done;
  net::async_write(s, net::buffer(a), [&](beast::error_code ec, std::size_t) { EXPECT_FALSE(ec); done.push_back('a'); });
  // `a` alone exceeds the limit: its write to the socket starts without a flush().
  EXPECT_EQ(s.next_layer().writes, 1);
  net::async_write(s, net::buffer(b), [&](beast::error_code ec, std::size_t) { EXPECT_FALSE(ec); done.push_back('b'); });
  net::async_write(s, net::buffer(c), [&](beast::error_code ec, std::size_t) { EXPECT_FALSE(ec); done.push_back('c'); });
  EXPECT_EQ(s.buffered(), 1000u);  // b + c fill the buffer while `a` is still being written
  const std::string d(100, 'd');
  net::async_write(s, net::buffer(d), [&](beast::error_code ec, std::size_t) { EXPECT_FALSE(ec); done.push_back('d'); });
  EXPECT_EQ(s.buffered(), 1000u);  // d waits: not copied
  p.ioc.poll();
  EXPECT_EQ(done, (std::vector<char>{'a', 'b', 'c', 'd'}));
  s.flush();
  p.ioc.poll();
  EXPECT_EQ(read_exactly(p.client, a.size() + b.size() + c.size() + d.size()), a + b + c + d);
}

TEST(CoalescingStream, AFailedSocketFailsLaterWrites) {
  SocketPair p;
  CoalescingStream<CountingStream> s(std::move(p.server));
  p.client.close();
  beast::error_code last;
  const std::string big(4 * 1024 * 1024, 'x');  // larger than the kernel's buffers: the peer's reset is seen
  for (int i = 0; i < 8 && !last; ++i) {
    net::async_write(s, net::buffer(big), [&](beast::error_code ec, std::size_t) { last = ec; });
    s.flush();
    p.ioc.run_for(std::chrono::milliseconds(200));
    p.ioc.restart();
  }
  EXPECT_TRUE(last) << "writes to a closed peer must fail, not pile up";
}

// End to end: a burst published faster than the socket drains arrives complete and in order at
// every client, through Beast over the coalescing layer.
TEST(WsServer, EveryClientReceivesEveryControlMessageOfABurstInOrder) {
  WsServer::Options o;
  o.ws_port = 0;
  o.http_enabled = false;
  o.queue_frames = 100000;
  std::atomic<int> subscribed{0};
  WsServer::Callbacks cb;
  cb.on_subscribe = [&](std::uint64_t, std::uint32_t) { ++subscribed; };
  WsServer server(o, cb);
  server.start();
  server.add_channels({foxglove::Channel{1, "/burst", "json", "test", "", "jsonschema"}});

  constexpr int kClients = 3, kMessages = 5000;
  struct Client {
    net::io_context ioc;
    websocket::stream<tcp::socket> ws{ioc};
  };
  std::vector<std::unique_ptr<Client>> clients;
  for (int c = 0; c < kClients; ++c) {
    auto cl = std::make_unique<Client>();
    cl->ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server.ws_port())));
    cl->ws.set_option(websocket::stream_base::decorator(
        [](websocket::request_type& req) { req.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1"); }));
    cl->ws.handshake("127.0.0.1", "/");
    beast::flat_buffer buf;
    bool advertised = false;
    while (!advertised) {  // serverInfo, then the advertisement of channel 1
      cl->ws.read(buf);
      const auto j = nlohmann::json::parse(beast::buffers_to_string(buf.data()), nullptr, false);
      buf.consume(buf.size());
      advertised = j.is_object() && j.value("op", "") == "advertise";
    }
    cl->ws.text(true);
    cl->ws.write(net::buffer(std::string(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]})")));
    clients.push_back(std::move(cl));
  }
  for (int tries = 0; tries < 1000 && subscribed.load() < kClients; ++tries)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(subscribed.load(), kClients);

  for (int i = 0; i < kMessages; ++i) server.publish(1, static_cast<std::uint64_t>(i), "m" + std::to_string(i), false);

  for (auto& cl : clients) {
    beast::flat_buffer buf;
    for (int i = 0; i < kMessages; ++i) {
      cl->ws.read(buf);
      const std::string data = beast::buffers_to_string(buf.data());
      buf.consume(buf.size());
      ASSERT_FALSE(cl->ws.got_text()) << data;
      ASSERT_GE(data.size(), 13u);
      ASSERT_EQ(static_cast<unsigned char>(data[0]), 0x01);  // Message Data
      std::uint32_t sub = 0;
      std::memcpy(&sub, data.data() + 1, 4);
      ASSERT_EQ(sub, 7u);
      ASSERT_EQ(data.substr(13), "m" + std::to_string(i));
    }
  }
  EXPECT_EQ(server.dropped_frames(), 0u);
  server.stop();
}

// Authentication at the handshake: refused with 401 and the reason without a token or with a
// wrong one; with a valid one the client is that operator.
TEST(WsServer, UpgradeNeedsAnOperatorsTokenWhenAuthenticating) {
  const std::string token = "a-valid-token-for-alice-0123456789abcdefghij";
  WsServer::Options o;
  o.ws_port = 0;
  o.http_enabled = false;
  o.auth = Authenticator({{"alice", token_digest(token)}});
  std::atomic<std::uint64_t> connected{0};
  WsServer::Callbacks cb;
  cb.on_connect = [&](std::uint64_t client) { connected = client; };
  WsServer server(o, cb);
  server.start();

  net::io_context ioc;
  auto attempt = [&](websocket::stream<tcp::socket>& ws, const std::string& authorization) {
    ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server.ws_port())));
    ws.set_option(websocket::stream_base::decorator([authorization](websocket::request_type& req) {
      req.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1");
      if (!authorization.empty()) req.set(beast::http::field::authorization, authorization);
    }));
    beast::error_code ec;
    ws.handshake("127.0.0.1", "/", ec);
    return ec;
  };
  for (const std::string& auth : {std::string(), std::string("Bearer wrong-token"), "Basic " + token}) {
    websocket::stream<tcp::socket> ws{ioc};
    EXPECT_EQ(attempt(ws, auth), websocket::error::upgrade_declined) << auth;
  }
  EXPECT_EQ(connected.load(), 0u) << "no refused client reached the node";

  websocket::stream<tcp::socket> ws{ioc};  // the control: kept open while the server is asked
  EXPECT_FALSE(attempt(ws, "Bearer " + token));
  for (int tries = 0; tries < 1000 && connected.load() == 0; ++tries)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_NE(connected.load(), 0u);
  EXPECT_EQ(server.operator_of(connected.load()).value_or("-"), "alice");
  server.stop();
}

TEST(WsServer, WithoutAuthenticationClientsHaveNoOperator) {
  WsServer::Options o;
  o.ws_port = 0;
  o.http_enabled = false;
  std::atomic<std::uint64_t> connected{0};
  WsServer::Callbacks cb;
  cb.on_connect = [&](std::uint64_t client) { connected = client; };
  WsServer server(o, cb);
  server.start();
  net::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server.ws_port())));
  ws.set_option(websocket::stream_base::decorator(
      [](websocket::request_type& req) { req.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1"); }));
  ws.handshake("127.0.0.1", "/");
  for (int tries = 0; tries < 1000 && connected.load() == 0; ++tries)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_NE(connected.load(), 0u);
  EXPECT_FALSE(server.operator_of(connected.load()).has_value());
  server.stop();
}

}  // namespace
}  // namespace usar::bridge
