#include "hmi_bridge/server/ws_server.h"

#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "common/core/log.h"
#include "hmi_bridge/server/coalescing_stream.h"

namespace usar::bridge {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using PlainStream = beast::tcp_stream;
using TlsStream = beast::ssl_stream<beast::tcp_stream>;

std::string mime_type(std::string_view path) {
  auto ends = [&](std::string_view ext) {
    return path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext;
  };
  if (ends(".html") || ends(".htm")) return "text/html; charset=utf-8";
  if (ends(".js") || ends(".mjs")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".json")) return "application/json";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  if (ends(".ico")) return "image/x-icon";
  if (ends(".wav")) return "audio/wav";
  if (ends(".map")) return "application/json";
  if (ends(".txt") || ends(".md")) return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

std::string resolve_static_path(const std::string& root, std::string_view url_path) {
  if (root.empty() || url_path.empty() || url_path[0] != '/') return {};
  std::string p(url_path.substr(0, url_path.find_first_of("?#")));
  if (p.find("..") != std::string::npos || p.find('\\') != std::string::npos || p.find('\0') != std::string::npos)
    return {};
  if (p.back() == '/') p += "index.html";
  return root + p;
}

namespace {

bool offers_subprotocol(const http::request<http::string_body>& req) {
  const auto v = req[http::field::sec_websocket_protocol];
  std::string_view s(v.data(), v.size());
  std::size_t pos = 0;
  while (pos <= s.size()) {
    std::size_t end = s.find(',', pos);
    if (end == std::string_view::npos) end = s.size();
    std::string_view t = s.substr(pos, end - pos);
    while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
    while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
    if (t == foxglove::kSubprotocol) return true;
    pos = end + 1;
  }
  return false;
}

std::string_view header(const http::request<http::string_body>& req, http::field f) {
  const auto v = req[f];
  return {v.data(), v.size()};
}

RequestCredentials credentials(const http::request<http::string_body>& req, bool websocket) {
  return RequestCredentials{header(req, http::field::authorization), header(req, http::field::cookie),
                            header(req, http::field::origin), header(req, http::field::host), websocket};
}

/// Pages a browser reaches before it has logged in.
bool is_login_page(std::string_view target) {
  target = target.substr(0, target.find_first_of("?#"));
  return target == "/login.html";
}

}  // namespace

struct WsServer::Impl : std::enable_shared_from_this<WsServer::Impl> {
  struct Client;

  Options opts;
  Callbacks cb;
  net::io_context ioc{1};
  std::optional<net::executor_work_guard<net::io_context::executor_type>> work;
  tcp::acceptor ws_acceptor{ioc};
  tcp::acceptor http_acceptor{ioc};
  std::thread thread;
  mutable std::mutex mutex;
  std::map<std::uint64_t, std::shared_ptr<Client>> clients;
  std::vector<foxglove::Channel> channels;
  std::set<std::uint32_t> channel_ids;
  std::uint64_t next_client = 1;
  std::atomic<std::uint64_t> dropped{0};
  std::vector<std::string> encodings{"json", "cdr"};
  std::string session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  std::optional<net::ssl::context> tls;  ///< set when the options name a certificate

  // A WebSocket client: what does not depend on the stream here, the I/O in ClientOn<NextLayer>
  // (plain TCP or TLS).
  struct Client : std::enable_shared_from_this<Client> {
    Impl& server;
    std::uint64_t id;
    beast::flat_buffer buffer;
    foxglove::Session session;
    OutboundQueue queue;
    bool writing = false;  // I/O thread only
    std::atomic<bool> kick_scheduled{false};
    std::atomic<bool> closed{false};
    std::atomic<bool> disconnecting{false};  ///< a close is on its way (the queue overflowed)
    Frame current;
    const std::optional<std::string> operator_id;  ///< whom the client authenticated as

    Client(Impl& s, std::uint64_t client_id, std::optional<std::string> op)
        : server(s), id(client_id), queue(s.opts.queue_frames), operator_id(std::move(op)) {}
    virtual ~Client() = default;
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    virtual void start(http::request<http::string_body> req) = 0;
    virtual void write_next() = 0;  // I/O thread
    virtual void close() = 0;

    /// The handshake is done: register, greet, tell the node.
    void accepted() {
      if (operator_id) log::info("hmi") << "WebSocket client " << id << " authenticated as operator '" << *operator_id << "'";
      {
        std::lock_guard<std::mutex> lock(server.mutex);
        server.clients[id] = shared_from_this();
        enqueue_control(foxglove::server_info(server.opts.name, {"clientPublish", "time"}, server.encodings,
                                              server.session_id, {{"system", "USAR Teleautonomy"}}));
        if (!server.channels.empty()) enqueue_control(foxglove::advertise(server.channels));
      }
      if (server.cb.on_connect) server.cb.on_connect(id);
    }

    /// One received message (text: the protocol's JSON; binary: client data).
    void on_message(const std::string& data, bool text) {
      if (text) {
        std::set<std::uint32_t> known;
        {
          std::lock_guard<std::mutex> lock(server.mutex);
          known = server.channel_ids;
        }
        std::vector<std::pair<std::uint32_t, std::uint32_t>> added;
        for (auto& reply : session.on_text(data, known, server.encodings, &added)) enqueue_control(std::move(reply));
        if (server.cb.on_subscribe)
          for (const auto& [sub, ch] : added) server.cb.on_subscribe(id, ch);
      } else {
        auto parsed = foxglove::parse_client_binary(data);
        if (auto* err = std::get_if<foxglove::ParseError>(&parsed)) {
          enqueue_control(foxglove::status(foxglove::StatusLevel::kError, "malformed binary message: " + err->message));
        } else {
          const auto& msg = std::get<foxglove::ClientData>(parsed);
          auto channel = session.client_channel(msg.channel_id);
          if (!channel) {
            enqueue_control(foxglove::status(foxglove::StatusLevel::kError,
                                             "message on client channel " + std::to_string(msg.channel_id) +
                                                 ", which was not advertised"));
          } else if (server.cb.on_client_message) {
            server.cb.on_client_message(id, *channel, msg.payload);
          }
        }
      }
    }

    // Any thread. `wake` = false when the caller wakes the I/O thread once for many clients (kick_all()).
    void enqueue(Frame f, bool wake = true) {
      if (closed.load() || disconnecting.load()) return;
      const bool droppable = f.droppable;
      const std::size_t before = queue.dropped();
      if (!queue.push(std::move(f))) {
        if (!disconnecting.exchange(true)) {
          log::warn("hmi") << "client " << id << " cannot keep up with control messages (" << server.opts.queue_frames
                           << " queued): disconnecting it";
          net::post(server.ioc, [self = shared_from_this()] { self->close(); });
        }
        return;
      }
      if (droppable && queue.dropped() != before) server.dropped.fetch_add(queue.dropped() - before);
      // One wake-up per burst, not per frame: the I/O thread drains everything queued.
      if (wake && !kick_scheduled.exchange(true)) net::post(server.ioc, [self = shared_from_this()] { self->kick(); });
    }
    void enqueue_control(std::string text) {
      enqueue(Frame{std::make_shared<const std::string>(std::move(text)), false, false, {}});
    }

    void kick() {
      kick_scheduled = false;
      if (!writing) write_next();
    }
  };

  template <class NextLayer>
  struct ClientOn final : Client {
    websocket::stream<CoalescingStream<NextLayer>> ws;  // one system call per drained burst

    ClientOn(Impl& s, std::uint64_t client_id, NextLayer next, std::optional<std::string> op)
        : Client(s, client_id, std::move(op)), ws(std::move(next)) {}

    std::shared_ptr<ClientOn> self() { return std::static_pointer_cast<ClientOn>(shared_from_this()); }

    void start(http::request<http::string_body> req) override {
      ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
        res.set(http::field::sec_websocket_protocol, foxglove::kSubprotocol);
        res.set(http::field::server, "usar_hmi_bridge");
      }));
      ws.read_message_max(server.opts.max_frame_bytes);
      ws.async_accept(req, [self = self()](beast::error_code ec) { self->on_accept(ec); });
    }

    void on_accept(beast::error_code ec) {
      if (ec) {
        log::warn("hmi") << "WebSocket handshake with client " << id << " failed: " << ec.message();
        return;
      }
      accepted();
      read();
    }

    void read() {
      ws.async_read(buffer, [self = self()](beast::error_code ec, std::size_t) { self->on_read(ec); });
    }

    void on_read(beast::error_code ec) {
      if (ec) {
        close();
        return;
      }
      const std::string data = beast::buffers_to_string(buffer.data());
      buffer.consume(buffer.size());
      on_message(data, ws.got_text());
      read();
    }

    void write_next() override {
      if (closed.load()) return;
      auto f = queue.pop();
      if (!f) {
        writing = false;
        ws.next_layer().flush();  // the queue is drained: send what the writes buffered
        return;
      }
      writing = true;
      current = std::move(*f);
      ws.binary(current.binary);
      const std::array<net::const_buffer, 2> bufs{net::buffer(current.prefix), net::buffer(*current.data)};
      ws.async_write(bufs, [self = self()](beast::error_code ec, std::size_t) {
        if (ec) {
          self->close();
          return;
        }
        self->write_next();
      });
    }

    void close() override {
      if (closed.exchange(true)) return;
      beast::error_code ignored;
      beast::get_lowest_layer(ws).socket().shutdown(tcp::socket::shutdown_both, ignored);
      beast::get_lowest_layer(ws).socket().close(ignored);
      {
        std::lock_guard<std::mutex> lock(server.mutex);
        server.clients.erase(id);
      }
      if (server.cb.on_disconnect) server.cb.on_disconnect(id);
    }
  };

  // A plain HTTP connection: static files, /api/config.json, or an upgrade to the WebSocket at /ws.
  // Over plain TCP (PlainStream) or TLS (TlsStream, after the handshake).
  template <class Stream>
  struct HttpConn : std::enable_shared_from_this<HttpConn<Stream>> {
    static constexpr bool kTls = std::is_same_v<Stream, TlsStream>;
    Impl& server;
    Stream stream;
    beast::flat_buffer buffer;
    http::request<http::string_body> req;
    bool websocket_only;

    HttpConn(Impl& s, Stream st, bool ws_only) : server(s), stream(std::move(st)), websocket_only(ws_only) {}

    void run() {
      if constexpr (kTls) {
        beast::get_lowest_layer(stream).expires_after(std::chrono::seconds(30));
        stream.async_handshake(net::ssl::stream_base::server, [self = this->shared_from_this()](beast::error_code ec) {
          if (ec) {
            log::warn("hmi") << "TLS handshake with " << self->peer() << " failed: " << ec.message();
            return;
          }
          self->read();
        });
      } else {
        read();
      }
    }

    void read() {
      req = {};
      beast::get_lowest_layer(stream).expires_after(std::chrono::seconds(30));
      http::async_read(stream, buffer, req, [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
        if (!ec) self->handle();
      });
    }

    template <class Body>
    void send(http::response<Body>&& res) {
      auto sp = std::make_shared<http::response<Body>>(std::move(res));
      http::async_write(stream, *sp, [self = this->shared_from_this(), sp](beast::error_code ec, std::size_t) {
        if (ec || sp->need_eof()) {
          beast::error_code ignored;
          beast::get_lowest_layer(self->stream).socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        self->read();
      });
    }

    http::response<http::string_body> text(http::status st, const std::string& body, const std::string& type) {
      http::response<http::string_body> res{st, req.version()};
      res.set(http::field::server, "usar_hmi_bridge");
      res.set(http::field::content_type, type);
      res.set(http::field::cache_control, "no-cache");
      res.keep_alive(req.keep_alive());
      res.body() = body;
      res.prepare_payload();
      return res;
    }

    /// The peer, for log lines about refusals.
    std::string peer() {
      beast::error_code ec;
      const auto ep = beast::get_lowest_layer(stream).socket().remote_endpoint(ec);
      return ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
    }

    /// A request refused for want of authentication: 401 with the reason (never the token).
    void refuse_unauthenticated(const AuthRefusal& r, bool websocket) {
      log::warn("hmi") << (websocket ? "WebSocket" : "HTTP") << " request from " << peer() << " refused: " << r.reason;
      auto res = text(http::status::unauthorized, r.reason + "\n", "text/plain; charset=utf-8");
      res.set(http::field::www_authenticate, "Bearer realm=\"usar\"");
      send(std::move(res));
    }

    /// POST /api/login {"token": "..."}: the console's login form. Success sets the session cookie.
    void login() {
      std::string token;
      try {
        const auto j = nlohmann::json::parse(req.body());
        if (j.is_object() && j.contains("token") && j["token"].is_string()) token = j["token"].get<std::string>();
      } catch (const nlohmann::json::exception&) {
      }
      const AuthResult who = server.opts.auth.authenticate(std::string_view(token));
      if (const auto* r = std::get_if<AuthRefusal>(&who)) {
        log::warn("hmi") << "console login from " << peer() << " refused: " << r->reason;
        send(text(http::status::unauthorized, nlohmann::json{{"error", r->reason}}.dump(), "application/json"));
        return;
      }
      const auto cookie_safe = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '~';
      };
      if (!std::all_of(token.begin(), token.end(), cookie_safe)) {
        send(text(http::status::bad_request,
                  nlohmann::json{{"error", "this token cannot be kept in a cookie (characters other than A-Z a-z 0-9 "
                                           "- _ . ~): give the operator a generated one"}}.dump(),
                  "application/json"));
        return;
      }
      const std::string& op = std::get<OperatorIdentity>(who).operator_id;
      log::info("hmi") << "console login of operator '" << op << "' from " << peer();
      auto res = text(http::status::ok, nlohmann::json{{"operator_id", op}}.dump(), "application/json");
      res.set(http::field::set_cookie,
              std::string(kSessionCookie) + "=" + token + "; Path=/; HttpOnly; SameSite=Strict" +
                  (kTls ? "; Secure" : ""));
      send(std::move(res));
    }

    void handle() {
      const bool upgrade = websocket::is_upgrade(req);
      std::optional<std::string> operator_id;
      const std::string_view url = std::string_view(req.target().data(), req.target().size());
      if (server.opts.auth.enabled()) {
        if (!upgrade && req.method() == http::verb::post && url == "/api/login") {
          login();
          return;
        }
        if (upgrade || !is_login_page(url)) {
          const AuthResult who = authenticate_request(server.opts.auth, credentials(req, upgrade));
          if (const auto* r = std::get_if<AuthRefusal>(&who)) {
            const bool page = !upgrade && (url == "/" || url.rfind("/index.html", 0) == 0) &&
                              header(req, http::field::accept).find("text/html") != std::string_view::npos;
            if (!page) {
              refuse_unauthenticated(*r, upgrade);
              return;
            }
            http::response<http::string_body> res{http::status::see_other, req.version()};  // a browser: log in first
            res.set(http::field::location, "/login.html");
            res.set(http::field::server, "usar_hmi_bridge");
            res.keep_alive(req.keep_alive());
            res.prepare_payload();
            send(std::move(res));
            return;
          }
          operator_id = std::get<OperatorIdentity>(who).operator_id;
        }
      }
      if (upgrade) {
        const std::string target(req.target());
        if (!websocket_only && target.rfind("/ws", 0) != 0) {
          send(text(http::status::not_found, "WebSocket endpoint is /ws\n", "text/plain"));
          return;
        }
        if (!offers_subprotocol(req)) {
          send(text(http::status::bad_request,
                    std::string("this server speaks the WebSocket subprotocol ") + foxglove::kSubprotocol + "\n",
                    "text/plain"));
          return;
        }
        std::uint64_t id;
        {
          std::lock_guard<std::mutex> lock(server.mutex);
          id = server.next_client++;
        }
        beast::get_lowest_layer(stream).expires_never();
        std::shared_ptr<Client> c;
        if constexpr (kTls)
          c = std::make_shared<ClientOn<TlsStream>>(server, id, std::move(stream), std::move(operator_id));
        else
          c = std::make_shared<ClientOn<PlainStream>>(server, id, PlainStream(stream.release_socket()),
                                                      std::move(operator_id));
        c->start(std::move(req));
        return;
      }
      if (websocket_only) {
        send(text(http::status::upgrade_required,
                  std::string("connect with a WebSocket client using subprotocol ") + foxglove::kSubprotocol + "\n",
                  "text/plain"));
        return;
      }
      if (req.method() != http::verb::get && req.method() != http::verb::head) {
        send(text(http::status::method_not_allowed, "only GET\n", "text/plain"));
        return;
      }
      const std::string target(req.target());
      if (target == "/api/config.json") {
        if (!operator_id) {
          send(text(http::status::ok, server.opts.config_json, "application/json"));
          return;
        }
        auto cfg = nlohmann::json::parse(server.opts.config_json, nullptr, false);
        if (!cfg.is_object()) cfg = nlohmann::json::object();
        cfg["operator_id"] = *operator_id;  // the console acts as the operator who logged in
        send(text(http::status::ok, cfg.dump(), "application/json"));
        return;
      }
      const std::string path = resolve_static_path(server.opts.web_root, target);
      std::error_code fs_ec;  // a name too long for the file system is "not found", not an exception
      if (path.empty() || !std::filesystem::is_regular_file(path, fs_ec)) {
        send(text(http::status::not_found, "not found: " + target + "\n", "text/plain"));
        return;
      }
      http::file_body::value_type body;
      beast::error_code ec;
      body.open(path.c_str(), beast::file_mode::scan, ec);
      if (ec) {
        send(text(http::status::internal_server_error, "cannot read " + target + "\n", "text/plain"));
        return;
      }
      const auto size = body.size();
      http::response<http::file_body> res{std::piecewise_construct, std::make_tuple(std::move(body)),
                                          std::make_tuple(http::status::ok, req.version())};
      res.set(http::field::server, "usar_hmi_bridge");
      res.set(http::field::content_type, mime_type(path));
      res.set(http::field::cache_control, "no-cache");
      res.content_length(size);
      res.keep_alive(req.keep_alive());
      send(std::move(res));
    }
  };

  void listen(tcp::acceptor& acc, const std::string& host, int port, const char* what) {
    beast::error_code ec;
    const auto addr = net::ip::make_address(host, ec);
    if (ec) throw std::runtime_error(std::string(what) + ": '" + host + "' is not an IP address");
    tcp::endpoint ep(addr, static_cast<unsigned short>(port));
    acc.open(ep.protocol(), ec);
    if (!ec) acc.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) acc.bind(ep, ec);
    if (!ec) acc.listen(net::socket_base::max_listen_connections, ec);
    if (ec)
      throw std::runtime_error(std::string("cannot listen for ") + what + " on " + host + ":" + std::to_string(port) +
                               ": " + ec.message());
  }

  void accept(tcp::acceptor& acc, bool ws_only) {
    // One I/O thread runs every handler, so sockets need no strand.
    acc.async_accept(ioc, [this, &acc, ws_only](beast::error_code ec, tcp::socket socket) {
      if (ec) {
        if (ec == net::error::operation_aborted) return;
      } else {
        socket.set_option(tcp::no_delay(true), ec);
        if (tls)
          std::make_shared<HttpConn<TlsStream>>(*this, TlsStream(std::move(socket), *tls), ws_only)->run();
        else
          std::make_shared<HttpConn<PlainStream>>(*this, PlainStream(std::move(socket)), ws_only)->run();
      }
      accept(acc, ws_only);
    });
  }

  // Any thread: one wake-up of the I/O thread for every client a publish() queued frames for (a
  // post is a system call; one per client per DDS sample was most of a sample's cost).
  std::atomic<bool> kick_all_scheduled{false};
  void kick_all() {
    if (kick_all_scheduled.exchange(true)) return;
    net::post(ioc, [this] {
      kick_all_scheduled = false;
      for (auto& c : snapshot())
        if (!c->writing && !c->closed.load()) c->write_next();
    });
  }

  std::vector<std::shared_ptr<Client>> snapshot() const {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<std::shared_ptr<Client>> out;
    for (const auto& [id, c] : clients) out.push_back(c);
    return out;
  }
};

WsServer::WsServer(Options opts, Callbacks cb) : impl_(std::make_shared<Impl>()) {
  impl_->opts = std::move(opts);
  impl_->cb = std::move(cb);
}

WsServer::~WsServer() { stop(); }

void WsServer::start() {
  auto& im = *impl_;
  if (!im.opts.tls_cert_file.empty()) {
    im.tls.emplace(net::ssl::context::tls_server);
    im.tls->set_options(net::ssl::context::default_workarounds | net::ssl::context::no_sslv2 |
                        net::ssl::context::no_sslv3 | net::ssl::context::no_tlsv1 | net::ssl::context::no_tlsv1_1 |
                        net::ssl::context::single_dh_use);
    beast::error_code ec;
    im.tls->use_certificate_chain_file(im.opts.tls_cert_file, ec);
    if (ec)
      throw std::runtime_error("hmi.tls.cert_file: cannot use '" + im.opts.tls_cert_file +
                               "' as a PEM certificate (chain): " + ec.message());
    im.tls->use_private_key_file(im.opts.tls_key_file, net::ssl::context::pem, ec);
    if (ec)
      throw std::runtime_error("hmi.tls.key_file: cannot use '" + im.opts.tls_key_file +
                               "' as the PEM private key of " + im.opts.tls_cert_file + ": " + ec.message());
  }
  im.listen(im.ws_acceptor, im.opts.ws_host, im.opts.ws_port, "the Foxglove WebSocket");
  ws_port_ = im.ws_acceptor.local_endpoint().port();
  im.accept(im.ws_acceptor, true);
  if (im.opts.http_enabled) {
    im.listen(im.http_acceptor, im.opts.http_host, im.opts.http_port, "the operator console (HTTP)");
    http_port_ = im.http_acceptor.local_endpoint().port();
    im.accept(im.http_acceptor, false);
  }
  im.work.emplace(im.ioc.get_executor());
  im.thread = std::thread([&im] {
    for (;;) {
      try {
        im.ioc.run();
        return;
      } catch (const std::exception& e) {
        log::error("hmi") << "network thread: " << e.what() << " (continuing)";
      }
    }
  });
}

void WsServer::stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  auto& im = *impl_;
  net::post(im.ioc, [&im] {
    beast::error_code ec;
    im.ws_acceptor.close(ec);
    im.http_acceptor.close(ec);
    for (auto& c : im.snapshot()) c->close();
  });
  im.work.reset();
  im.ioc.stop();
  im.thread.join();
}

void WsServer::add_channels(const std::vector<foxglove::Channel>& chs) {
  std::vector<std::shared_ptr<Impl::Client>> clients;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (const auto& c : chs) {
      impl_->channels.push_back(c);
      impl_->channel_ids.insert(c.id);
    }
    for (const auto& [id, c] : impl_->clients) clients.push_back(c);
  }
  const std::string msg = foxglove::advertise(chs);
  for (auto& c : clients) c->enqueue_control(msg);
}

void WsServer::publish(std::uint32_t channel, std::uint64_t ts, std::string_view payload, bool droppable) {
  publish_lazy(channel, ts, [&] { return std::string(payload); }, droppable);
}

bool WsServer::publish_lazy(std::uint32_t channel, std::uint64_t ts, const std::function<std::string()>& make,
                            bool droppable) {
  std::shared_ptr<const std::string> payload;
  for (auto& c : impl_->snapshot()) {
    for (std::uint32_t sub : c->session.subscriptions_for(channel)) {
      if (!payload) {
        payload = std::make_shared<const std::string>(make());
        if (payload->empty()) return false;
      }
      c->enqueue(Frame{payload, true, droppable, foxglove::message_data_header(sub, ts)}, false);
    }
  }
  if (payload) impl_->kick_all();
  return payload != nullptr;
}

void WsServer::publish_to(std::uint64_t client, std::uint32_t channel, std::uint64_t ts, std::string_view payload) {
  std::shared_ptr<Impl::Client> c;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    auto it = impl_->clients.find(client);
    if (it == impl_->clients.end()) return;
    c = it->second;
  }
  auto shared = std::make_shared<const std::string>(payload);
  for (std::uint32_t sub : c->session.subscriptions_for(channel))
    c->enqueue(Frame{shared, true, false, foxglove::message_data_header(sub, ts)});
}

bool WsServer::has_subscribers(std::uint32_t channel) const {
  for (auto& c : impl_->snapshot())
    if (!c->session.subscriptions_for(channel).empty()) return true;
  return false;
}

bool WsServer::has_subscribers_in(std::uint32_t first, std::uint32_t count) const {
  for (auto& c : impl_->snapshot())
    if (c->session.subscribes_in(first, count)) return true;
  return false;
}

void WsServer::broadcast_time(std::uint64_t ts) {
  auto frame = std::make_shared<const std::string>(foxglove::time_frame(ts));
  for (auto& c : impl_->snapshot()) c->enqueue(Frame{frame, true, true, {}}, false);
  impl_->kick_all();
}

void WsServer::send_status(std::uint64_t client, foxglove::StatusLevel level, const std::string& message) {
  std::shared_ptr<Impl::Client> c;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    auto it = impl_->clients.find(client);
    if (it == impl_->clients.end()) return;
    c = it->second;
  }
  c->enqueue_control(foxglove::status(level, message));
}

std::size_t WsServer::client_count() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

bool WsServer::authenticating() const { return impl_->opts.auth.enabled(); }

bool WsServer::tls() const { return impl_->tls.has_value(); }

std::optional<std::string> WsServer::operator_of(std::uint64_t client) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto it = impl_->clients.find(client);
  if (it == impl_->clients.end()) return std::nullopt;
  return it->second->operator_id;
}

std::uint64_t WsServer::dropped_frames() const { return impl_->dropped.load(); }

}  // namespace usar::bridge
