// The live stream under load: N concurrent WebSocket clients on loopback,
// each sending glove + controller samples at a fixed rate to an in-process
// server, for a bounded time (EGOTWIN_BENCH_STREAM_S, default 60 s).
// Per sample: the server's receipt-to-answer time (mapping + IK + collision
// check, plus any wait) and the client's round trip.
//
// The clients speak RFC 6455 over plain sockets with TCP_NODELAY, so the
// round trip measures the server, not a client library's buffering.
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "replay/server/server.h"
#include "tests/bench/bench_support.h"
#include "tests/support/temp_dir.h"

namespace egotwin::bench {

namespace {

constexpr double kRate = 100;  // Hz per stream

double rssMb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024;
  return 0;
}

struct StreamClient {
  std::mutex m;
  std::vector<Clock::time_point> sent;  // per sample index
  std::vector<double> server_ms, round_trip_ms;
  std::size_t answered = 0, dropped = 0, errors = 0;
  std::atomic<bool> opened{false};
  int fd = -1;
  std::thread reader;
};

bool sendAll(int fd, const std::string& bytes) {
  for (std::size_t off = 0; off < bytes.size();) {
    const ssize_t n = ::send(fd, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

bool recvAll(int fd, char* buf, std::size_t len) {
  for (std::size_t off = 0; off < len;) {
    const ssize_t n = ::recv(fd, buf + off, len - off, 0);
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

// A client's text frame: masked, as RFC 6455 requires (a fixed mask is enough here).
void sendText(int fd, const std::string& text) {
  std::string frame;
  frame += static_cast<char>(0x81);
  if (text.size() < 126) {
    frame += static_cast<char>(0x80 | text.size());
  } else {
    frame += static_cast<char>(0x80 | 126);
    frame += static_cast<char>((text.size() >> 8) & 0xff);
    frame += static_cast<char>(text.size() & 0xff);
  }
  const unsigned char mask[4] = {0x12, 0x34, 0x56, 0x78};
  frame.append(reinterpret_cast<const char*>(mask), 4);
  for (std::size_t i = 0; i < text.size(); ++i) frame += static_cast<char>(text[i] ^ mask[i % 4]);
  sendAll(fd, frame);
}

int connectStream(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return ::close(fd), -1;
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  sendAll(fd, "GET /v1/stream HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
              "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
  std::string head;
  char c;
  while (head.size() < 4096 && head.find("\r\n\r\n") == std::string::npos && recvAll(fd, &c, 1)) head += c;
  if (head.find(" 101 ") == std::string::npos) return ::close(fd), -1;
  return fd;
}

void onText(StreamClient& c, const std::string& text) {
  const auto now = Clock::now();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception&) {
    return;
  }
  const std::string type = j.value("type", "");
  std::lock_guard<std::mutex> lock(c.m);
  if (type == "opened") {
    c.opened = true;
  } else if (type == "targets") {
    const auto i = static_cast<std::size_t>(std::llround(j["t"].get<double>() * kRate));
    ++c.answered;
    c.dropped += j["dropped"].get<std::size_t>();
    c.server_ms.push_back(j["latency_ms"].get<double>());
    if (i < c.sent.size()) c.round_trip_ms.push_back(std::chrono::duration<double, std::milli>(now - c.sent[i]).count());
  } else if (type == "error") {
    ++c.errors;
  }
}

// Server frames are unmasked; text frames are handed on, the rest skipped.
void readFrames(StreamClient& c) {
  std::string payload;
  for (;;) {
    unsigned char h[2];
    if (!recvAll(c.fd, reinterpret_cast<char*>(h), 2)) return;
    std::uint64_t len = h[1] & 0x7f;
    if (len == 126) {
      unsigned char e[2];
      if (!recvAll(c.fd, reinterpret_cast<char*>(e), 2)) return;
      len = (e[0] << 8) | e[1];
    } else if (len == 127) {
      unsigned char e[8];
      if (!recvAll(c.fd, reinterpret_cast<char*>(e), 8)) return;
      len = 0;
      for (unsigned char b : e) len = (len << 8) | b;
    }
    payload.resize(len);
    if (len && !recvAll(c.fd, payload.data(), len)) return;
    const int opcode = h[0] & 0x0f;
    if (opcode == 0x8) return;
    if (opcode == 0x1) onText(c, payload);
  }
}

std::string sampleMessage(std::size_t i, double rate) {
  const double curl = 30 + 20 * std::sin(0.3 * i / rate * 100);
  std::vector<double> glove = {0, 10, 20, 10};
  for (int f = 0; f < 4; ++f) glove.insert(glove.end(), {curl, 0, curl, curl});
  const double sway = 0.05 * std::sin(2 * M_PI * 0.5 * i / rate);
  nlohmann::json j = {{"type", "sample"},
                      {"t", i / rate},
                      {"glove_left", glove},
                      {"glove_right", glove},
                      {"controller_left", {{"p", {-0.25 + sway, -0.3, -0.35}}, {"q", {0, 0, 0, 1}}}},
                      {"controller_right", {{"p", {0.25 + sway, -0.3, -0.35}}, {"q", {0, 0, 0, 1}}}}};
  return j.dump();
}

// Four streams for duration_s, each opened with repair on or off.
nlohmann::json runStreams(double duration_s, bool repair) {
  const int streams = 4;
  const double rate = kRate;
  test::TempDir dir;
  replay::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.state_dir = (dir.path() / "state").string();
  options.data_root = dir.path().string();
  options.workers = 0;
  options.watchdog_s = 1;
  replay::Server server(options);

  std::vector<std::unique_ptr<StreamClient>> clients;
  for (int s = 0; s < streams; ++s) {
    auto c = std::make_unique<StreamClient>();
    c->fd = connectStream(server.port());
    if (c->fd < 0) return {{"error", "cannot open a WebSocket on the server"}};
    sendText(c->fd, nlohmann::json{{"type", "open"}, {"robot", "r1pro_tesollo"}, {"repair", repair}}.dump());
    c->reader = std::thread([p = c.get()] { readFrames(*p); });
    clients.push_back(std::move(c));
  }
  for (int i = 0; i < 600; ++i) {  // the rigs load once: up to 60 s
    bool all = true;
    for (const auto& c : clients) all = all && c->opened;
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double rss_start = rssMb();
  const std::size_t n = static_cast<std::size_t>(duration_s * rate);
  for (auto& c : clients) c->sent.resize(n);
  std::vector<std::thread> senders;
  for (int s = 0; s < streams; ++s)
    senders.emplace_back([&, s] {
      const auto start = Clock::now() + std::chrono::microseconds(2500 * s);  // streams out of phase
      for (std::size_t i = 0; i < n; ++i) {
        std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i / rate)));
        const std::string msg = sampleMessage(i, rate);
        {
          std::lock_guard<std::mutex> lock(clients[s]->m);
          clients[s]->sent[i] = Clock::now();
        }
        sendText(clients[s]->fd, msg);
      }
    });
  for (auto& t : senders) t.join();
  // The last answers: every sample is answered or reported dropped.
  for (int i = 0; i < 100; ++i) {
    bool all = true;
    for (const auto& c : clients) {
      std::lock_guard<std::mutex> lock(c->m);
      all = all && c->answered + c->dropped >= n;
    }
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double rss_end = rssMb();
  std::vector<double> server_ms, rtt_ms;
  std::size_t answered = 0, dropped = 0, errors = 0;
  for (auto& c : clients) {
    std::lock_guard<std::mutex> lock(c->m);
    server_ms.insert(server_ms.end(), c->server_ms.begin(), c->server_ms.end());
    rtt_ms.insert(rtt_ms.end(), c->round_trip_ms.begin(), c->round_trip_ms.end());
    answered += c->answered;
    dropped += c->dropped;
    errors += c->errors;
  }
  for (auto& c : clients) {
    ::shutdown(c->fd, SHUT_RDWR);
    c->reader.join();
    ::close(c->fd);
  }
  server.stop();
  const std::size_t sent = n * streams;
  return {{"streams", streams},
          {"rate_hz", rate},
          {"duration_s", duration_s},
          {"sent", sent},
          {"answered", answered},
          {"dropped", dropped},
          {"unaccounted", sent - std::min(sent, answered + dropped)},
          {"errors", errors},
          {"p50_ms", quantile(server_ms, 0.5)},
          {"p99_ms", quantile(server_ms, 0.99)},
          {"max_ms", server_ms.empty() ? 0 : *std::max_element(server_ms.begin(), server_ms.end())},
          {"round_trip_p50_ms", quantile(rtt_ms, 0.5)},
          {"round_trip_p99_ms", quantile(rtt_ms, 0.99)},
          {"rss_mb_start", rss_start},
          {"rss_mb_end", rss_end},
          {"note", "p50_ms/p99_ms: server receipt to answer per sample (mapping + arm IK + self-collision check); "
                   "round trip: client send to answer over loopback; no rendering"}};
}

}  // namespace

nlohmann::json benchStream() {
  const char* env = std::getenv("EGOTWIN_BENCH_STREAM_S");
  const double duration_s = env ? std::atof(env) : 60;
  nlohmann::json out = runStreams(duration_s, false);
  // The same with each sample's hand pose repaired (docs/repair.md).
  out["repair"] = runStreams(duration_s, true);
  return out;
}

}  // namespace egotwin::bench
