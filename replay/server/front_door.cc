#include "replay/server/front_door.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <list>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/server/http_parse.h"

namespace egotwin::replay {

namespace {

using Clock = std::chrono::steady_clock;

// Bytes held per direction of a pipe before its source is no longer read.
constexpr std::size_t kPipeBuffer = 1 << 20;
constexpr std::size_t kReadChunk = 64 << 10;
// How long a refused request's unread bytes are drained before the close
// (closing with unread bytes resets the connection, and the client may
// lose the answer).
constexpr double kLingerS = 1.0;

Clock::time_point after(double s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}


const char* reason(int status) {
  switch (status) {
    case 200: return "OK";
    case 400: return "Bad Request";
    case 405: return "Method Not Allowed";
    case 411: return "Length Required";
    case 413: return "Payload Too Large";
    case 426: return "Upgrade Required";
    case 431: return "Request Header Fields Too Large";
    case 502: return "Bad Gateway";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

std::string reply(int status, const nlohmann::json& body, bool head_only = false) {
  // Bytes of the request quoted in a message may not be UTF-8: replaced, never thrown on.
  const std::string b = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string r = "HTTP/1.1 " + std::to_string(status) + " " + reason(status) +
                  "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(b.size()) +
                  "\r\nCache-Control: no-store\r\nConnection: close\r\n";
  if (status == 503) r += "Retry-After: 1\r\n";
  r += "\r\n";
  if (!head_only) r += b;
  return r;
}

void setNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

// The head as the backend gets it: the request line, the fields as parsed
// (tabs in values made spaces), and for plain requests "Connection: close"
// in place of the client's connection fields.
std::string forwardedHead(const std::string& raw, const RequestHead& h, bool stream) {
  std::string head = raw.substr(0, raw.find("\r\n") + 2);
  for (const auto& [name, value] : h.headers) {
    if (!stream && (name == "connection" || name == "keep-alive" || name == "proxy-connection")) continue;
    head += name + ": " + value + "\r\n";
  }
  return head + (stream ? "\r\n" : "Connection: close\r\n\r\n");
}

}  // namespace

struct FrontDoor::Impl {
  enum class Phase { kHead, kBody, kConnecting, kPipe, kReply, kLinger };
  struct Conn;
  struct Endpoint {
    Conn* conn = nullptr;
    bool backend = false;
  };
  struct Conn {
    int client = -1, backend = -1;
    Phase phase = Phase::kHead;
    std::string from_client, to_client;  // bytes waiting to be written to the backend, to the client
    std::size_t request_bytes = 0;       // head + body, once the head is read
    Clock::time_point deadline;
    bool stream = false, client_eof = false, backend_eof = false, dead = false;
    std::uint32_t client_mask = 0, backend_mask = 0;
    Endpoint client_end{this, false}, backend_end{this, true};
  };

  FrontDoorOptions options;
  FrontDoorCounters counters;
  int listener = -1, epoll = -1, wake = -1, port = 0;
  Endpoint listener_end, wake_end;
  std::list<Conn> conns;
  std::thread thread;
  std::atomic<bool> stopping{false};

  void run();
  void accept();
  void onEvent(Endpoint& e, std::uint32_t events);
  void onClientData(Conn& c);
  void dispatch(Conn& c, const RequestHead& h);
  void answer(Conn& c, int status, const nlohmann::json& body, bool head_only = false);
  void connectBackend(Conn& c);
  bool flush(int fd, std::string& pending);
  void update(Conn& c);
  void close(Conn& c);
  void expire();
};

FrontDoor::FrontDoor(FrontDoorOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.options = std::move(options);
  const std::string& listen = im.options.listen;
  const auto colon = listen.rfind(':');
  std::string host = colon == std::string::npos ? "" : listen.substr(0, colon);
  const std::string port = colon == std::string::npos ? listen : listen.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  addrinfo hints{}, *found = nullptr;
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  if (port.empty() || getaddrinfo(host.empty() ? nullptr : host.c_str(), port.c_str(), &hints, &found) != 0)
    throw std::runtime_error("cannot listen on " + listen + " (not HOST:PORT)");
  for (addrinfo* a = found; a && im.listener < 0; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 4096) == 0) {
      im.listener = fd;
      sockaddr_storage bound{};
      socklen_t len = sizeof bound;
      getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);
      im.port = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                                  : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
    } else {
      ::close(fd);
    }
  }
  freeaddrinfo(found);
  if (im.listener < 0) throw std::runtime_error("cannot listen on " + listen + " (address in use, or not HOST:PORT)");
  setNonBlocking(im.listener);
  im.epoll = epoll_create1(EPOLL_CLOEXEC);
  im.wake = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.ptr = &im.listener_end;
  epoll_ctl(im.epoll, EPOLL_CTL_ADD, im.listener, &ev);
  ev.data.ptr = &im.wake_end;
  epoll_ctl(im.epoll, EPOLL_CTL_ADD, im.wake, &ev);
  im.thread = std::thread([&im] { im.run(); });
}

FrontDoor::~FrontDoor() { stop(); }

int FrontDoor::port() const { return impl_->port; }

const FrontDoorCounters& FrontDoor::counters() const { return impl_->counters; }

void FrontDoor::stop() {
  Impl& im = *impl_;
  if (!im.thread.joinable()) return;
  im.stopping = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = write(im.wake, &one, sizeof one);
  im.thread.join();
  for (auto& c : im.conns) im.close(c);
  im.conns.clear();
  ::close(im.listener);
  ::close(im.epoll);
  ::close(im.wake);
}

void FrontDoor::Impl::run() {
  std::vector<epoll_event> events(256);
  while (!stopping) {
    const int n = epoll_wait(epoll, events.data(), static_cast<int>(events.size()), 100);
    for (int i = 0; i < n && !stopping; ++i) {
      auto* e = static_cast<Endpoint*>(events[i].data.ptr);
      if (e == &listener_end) accept();
      else if (e == &wake_end) break;
      else if (!e->conn->dead) onEvent(*e, events[i].events);
    }
    expire();
    conns.remove_if([](const Conn& c) { return c.dead; });
  }
}

void FrontDoor::Impl::accept() {
  for (;;) {
    const int fd = accept4(listener, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN, or out of descriptors (the backlog keeps them)
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    Conn& c = conns.emplace_back();
    c.client = fd;
    c.deadline = after(options.head_timeout_s);
    ++counters.accepted;
    ++counters.open_connections;
    update(c);
  }
}

// Writes what it can; false on a broken connection.
bool FrontDoor::Impl::flush(int fd, std::string& pending) {
  while (!pending.empty()) {
    const ssize_t k = send(fd, pending.data(), pending.size(), MSG_NOSIGNAL);
    if (k > 0) {
      pending.erase(0, static_cast<std::size_t>(k));
    } else if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return true;
    } else if (k < 0 && errno == EINTR) {
      continue;
    } else {
      return false;
    }
  }
  return true;
}

void FrontDoor::Impl::onEvent(Endpoint& e, std::uint32_t events) {
  Conn& c = *e.conn;
  if (!e.backend) {
    if (events & (EPOLLERR | EPOLLHUP)) return close(c);  // both ways shut: nobody to answer
    if (events & (EPOLLIN | EPOLLRDHUP)) onClientData(c);
    if (c.dead) return;
    if (events & EPOLLOUT) {
      if (!flush(c.client, c.to_client)) return close(c);
      if (c.to_client.empty()) {
        if (c.phase == Phase::kReply) {
          shutdown(c.client, SHUT_WR);
          c.phase = Phase::kLinger;
          c.deadline = after(kLingerS);
        } else if (c.phase == Phase::kPipe && c.backend_eof) {
          return close(c);
        }
      }
    }
  } else {
    if (c.phase == Phase::kConnecting && (events & (EPOLLOUT | EPOLLERR | EPOLLHUP))) {
      int err = 0;
      socklen_t len = sizeof err;
      getsockopt(c.backend, SOL_SOCKET, SO_ERROR, &err, &len);
      if (err != 0) {
        ::close(c.backend);
        c.backend = -1;
        if (c.stream) --counters.open_streams, c.stream = false;
        return answer(c, 502, {{"error", "the server's backend did not accept the request"}});
      }
      c.phase = Phase::kPipe;
      c.deadline = after(options.idle_timeout_s);
    }
    if (c.phase == Phase::kPipe) {
      if (events & (EPOLLIN | EPOLLHUP | EPOLLRDHUP | EPOLLERR)) {
        char buf[kReadChunk];
        const ssize_t k = recv(c.backend, buf, sizeof buf, 0);
        if (k > 0) {
          c.to_client.append(buf, static_cast<std::size_t>(k));
          c.deadline = after(options.idle_timeout_s);
        } else if (k == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
          c.backend_eof = true;
        }
        if (!flush(c.client, c.to_client)) return close(c);
        if (c.backend_eof && c.to_client.empty()) return close(c);
      }
      if (events & EPOLLOUT) {
        if (!flush(c.backend, c.from_client)) c.backend_eof = true;
        if (c.from_client.empty() && c.client_eof) shutdown(c.backend, SHUT_WR);
      }
    }
  }
  if (!c.dead) update(c);
}

void FrontDoor::Impl::onClientData(Conn& c) {
  char buf[kReadChunk];
  const bool reading = c.phase == Phase::kHead || c.phase == Phase::kBody || c.phase == Phase::kLinger ||
                       (c.phase == Phase::kPipe && c.from_client.size() < kPipeBuffer) || c.phase == Phase::kConnecting;
  if (!reading) return;
  const ssize_t k = recv(c.client, buf, sizeof buf, 0);
  if (k == 0 || (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
    c.client_eof = true;
    if (c.phase == Phase::kPipe || c.phase == Phase::kConnecting) {
      if (c.stream) return close(c);
      // Half-closed after its request: the answer still goes back.
      if (c.from_client.empty() && c.phase == Phase::kPipe) shutdown(c.backend, SHUT_WR);
      return;
    }
    return close(c);
  }
  if (k < 0) return;
  if (c.phase == Phase::kLinger) return;  // refused: drained and dropped
  c.from_client.append(buf, static_cast<std::size_t>(k));
  if (c.phase == Phase::kPipe) {
    c.deadline = after(options.idle_timeout_s);
    if (!flush(c.backend, c.from_client)) c.backend_eof = true;
    return;
  }
  if (c.phase == Phase::kConnecting) return;
  if (c.phase == Phase::kHead) {
    const std::size_t end = c.from_client.find("\r\n\r\n");
    if (end == std::string::npos) {
      if (c.from_client.size() > options.max_head_bytes)
        answer(c, 431, {{"error", "request head over " + std::to_string(options.max_head_bytes) + " bytes"}});
      return;
    }
    if (end + 4 > options.max_head_bytes)
      return answer(c, 431, {{"error", "request head over " + std::to_string(options.max_head_bytes) + " bytes"}});
    RequestHead h;
    if (!parseRequestHead(c.from_client.substr(0, end + 4), h))
      return answer(c, 400, {{"error", "malformed request head (not HTTP/1.x, or a header that is not name: value)"}});
    return dispatch(c, h);
  }
  // The body.
  if (c.from_client.size() >= c.request_bytes) connectBackend(c);
}

void FrontDoor::Impl::dispatch(Conn& c, const RequestHead& h) {
  const bool head_only = h.method == "HEAD";
  if (h.path == "/healthz" || h.path == "/readyz") {
    if (h.method != "GET" && !head_only) return answer(c, 405, {{"error", h.method + " " + h.path + ": only GET"}});
    if (h.path == "/healthz") return answer(c, 200, {{"status", "alive"}}, head_only);
    std::string why;
    const bool ok = !options.ready || options.ready(why);
    return ok ? answer(c, 200, {{"status", "ready"}}, head_only)
              : answer(c, 503, {{"status", "not ready"}, {"why", why}}, head_only);
  }
  const std::size_t head_len = c.from_client.find("\r\n\r\n") + 4;
  const std::string* upgrade = h.find("upgrade");
  const bool stream_path = h.path == options.stream_path || h.path == options.foxglove_path;
  if (stream_path && upgrade && lower(*upgrade) == "websocket") {
    if (static_cast<int>(counters.open_streams) >= options.max_streams) {
      ++counters.refused_streams;
      return answer(c, 503, {{"error", "stream cap reached: " + std::to_string(options.max_streams) +
                                           " streams are open; try again when one closes"}});
    }
    ++counters.open_streams;
    c.stream = true;
    c.from_client = forwardedHead(c.from_client, h, true) + c.from_client.substr(head_len);
    return connectBackend(c);
  }
  if (h.path == options.stream_path)
    return answer(c, 426, {{"error", h.path + " is a WebSocket: send an upgrade (Upgrade: websocket)"}});
  if (h.find("transfer-encoding"))
    return answer(c, 411, {{"error", "send the body with Content-Length (chunked request bodies are not taken)"}});
  std::size_t body = 0;
  if (const std::string* cl = h.find("content-length")) {
    if (cl->empty() || cl->size() > 18 || !std::all_of(cl->begin(), cl->end(), ::isdigit))
      return answer(c, 400, {{"error", "Content-Length: '" + *cl + "' is not a byte count"}});
    body = std::stoull(*cl);
    if (body > options.max_body_bytes)
      return answer(c, 413, {{"error", "request body of " + *cl + " bytes is over the limit of " +
                                           std::to_string(options.max_body_bytes)}});
  }
  // One request per connection: "Connection: close".
  const std::string head = forwardedHead(c.from_client, h, false);
  c.from_client = head + c.from_client.substr(head_len);
  c.request_bytes = head.size() + body;
  c.phase = Phase::kBody;
  c.deadline = after(options.body_timeout_s);
  if (c.from_client.size() >= c.request_bytes) connectBackend(c);
}

void FrontDoor::Impl::answer(Conn& c, int status, const nlohmann::json& body, bool head_only) {
  c.to_client = reply(status, body, head_only);
  c.from_client.clear();
  c.phase = Phase::kReply;
  c.deadline = after(options.idle_timeout_s);
  if (!flush(c.client, c.to_client)) return close(c);
  if (c.to_client.empty()) {
    shutdown(c.client, SHUT_WR);
    c.phase = Phase::kLinger;
    c.deadline = after(kLingerS);
  }
  update(c);
}

void FrontDoor::Impl::connectBackend(Conn& c) {
  c.backend = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(options.backend_port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const int one = 1;
  if (c.backend >= 0) setsockopt(c.backend, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  if (c.backend < 0 ||
      (::connect(c.backend, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno != EINPROGRESS)) {
    if (c.backend >= 0) ::close(c.backend);
    c.backend = -1;
    if (c.stream) --counters.open_streams, c.stream = false;
    return answer(c, 502, {{"error", "the server's backend did not accept the request"}});
  }
  c.phase = Phase::kConnecting;
  c.deadline = after(options.idle_timeout_s);
  update(c);
}

void FrontDoor::Impl::update(Conn& c) {
  std::uint32_t cm = 0, bm = 0;
  switch (c.phase) {
    case Phase::kHead:
    case Phase::kBody:
    case Phase::kLinger: cm = EPOLLIN | EPOLLRDHUP; break;
    case Phase::kReply: cm = EPOLLOUT; break;
    case Phase::kConnecting: bm = EPOLLOUT; break;
    case Phase::kPipe:
      if (!c.client_eof && c.from_client.size() < kPipeBuffer) cm |= EPOLLIN | EPOLLRDHUP;
      if (!c.to_client.empty()) cm |= EPOLLOUT;
      if (!c.backend_eof && c.to_client.size() < kPipeBuffer) bm |= EPOLLIN | EPOLLRDHUP;
      if (!c.from_client.empty()) bm |= EPOLLOUT;
      break;
  }
  // Each descriptor is added once (kAdded marks it), then modified when
  // what its phase wants changes.
  constexpr std::uint32_t kAdded = 0x80000000u;
  auto modify = [&](int fd, std::uint32_t& current, std::uint32_t want, Endpoint& end) {
    if (fd < 0) return;
    epoll_event ev{};
    ev.data.ptr = &end;
    if (!(current & kAdded)) {
      ev.events = want;
      epoll_ctl(epoll, EPOLL_CTL_ADD, fd, &ev);
    } else if ((current & ~kAdded) != want) {
      ev.events = want;
      epoll_ctl(epoll, EPOLL_CTL_MOD, fd, &ev);
    }
    current = kAdded | want;
  };
  modify(c.client, c.client_mask, cm, c.client_end);
  modify(c.backend, c.backend_mask, bm, c.backend_end);
}

void FrontDoor::Impl::close(Conn& c) {
  if (c.dead) return;
  c.dead = true;
  if (c.client >= 0) ::close(c.client), --counters.open_connections;
  if (c.backend >= 0) ::close(c.backend);
  if (c.stream) --counters.open_streams;
  c.client = c.backend = -1;
}

void FrontDoor::Impl::expire() {
  const auto now = Clock::now();
  for (Conn& c : conns) {
    if (c.dead || c.stream || now < c.deadline) continue;
    if (c.phase == Phase::kHead || c.phase == Phase::kBody) ++counters.dropped_slow;
    close(c);
  }
}

}  // namespace egotwin::replay
