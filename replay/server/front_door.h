// The server's front door: one epoll thread owns the listening socket and
// holds every connection, at no thread's cost, until its request has
// arrived: the head within a header timeout (2 s by default), the body
// (up to the body limit) within a body timeout. Only whole requests reach
// CivetWeb, which listens on loopback behind it; so no number of slow or
// half-open clients ties up CivetWeb's threads (each of which a connection
// would otherwise hold for its whole request timeout).
//
// Here, before CivetWeb: GET /healthz and /readyz are answered (so probes
// answer even when every stream slot is taken), stream upgrades beyond the
// stream cap are refused with 503, over-long heads get 431 and bodies over
// the limit 413. Plain requests go on with "Connection: close" (one request
// per connection: a kept-alive connection would reach CivetWeb unbuffered);
// a stream upgrade is piped both ways for the stream's life.
//
// Ports: in  client connections on the listen address; the backend's
//            loopback port; a readiness check;
//        out the backend's replies, piped (with backpressure: at most
//            kPipeBuffer bytes held per direction); counters for /metrics.
// Called by replay/server/server.cc.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace egotwin::replay {

struct FrontDoorOptions {
  std::string listen = "127.0.0.1:8700";  // HOST:PORT; port 0: any free one
  int backend_port = 0;                   // CivetWeb, on 127.0.0.1
  double head_timeout_s = 2;              // a request head not whole by then: the connection is dropped
  double body_timeout_s = 30;             // the same for its body
  double idle_timeout_s = 120;            // a piped plain request with no bytes either way this long
  std::size_t max_head_bytes = 16384;     // larger heads get 431
  std::size_t max_body_bytes = 1 << 20;   // larger bodies get 413
  int max_streams = 100;                  // open stream upgrades; beyond: 503
  std::string stream_path = "/v1/stream";
  // Foxglove's live WebSocket (replay/server/foxglove_live.h): upgrades
  // here are streams too, under the same cap.
  std::string foxglove_path = "/";
  // Whether the server can take work, and why not: GET /readyz (200 or 503).
  std::function<bool(std::string& why)> ready;
};

struct FrontDoorCounters {
  std::atomic<std::size_t> accepted{0};
  std::atomic<std::size_t> dropped_slow{0};     // heads or bodies past their timeout
  std::atomic<std::size_t> refused_streams{0};  // upgrades beyond the cap
  std::atomic<std::size_t> open_connections{0};
  std::atomic<std::size_t> open_streams{0};
};

class FrontDoor {
 public:
  // Binds and starts the thread; throws std::runtime_error when it cannot listen.
  explicit FrontDoor(FrontDoorOptions options);
  ~FrontDoor();  // stop()
  FrontDoor(const FrontDoor&) = delete;
  FrontDoor& operator=(const FrontDoor&) = delete;

  int port() const;
  const FrontDoorCounters& counters() const;
  // Closes the listening socket and every connection; joins the thread.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace egotwin::replay
