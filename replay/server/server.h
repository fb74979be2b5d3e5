// The GUI-less server: batch jobs over HTTP/JSON and live teleop over a
// WebSocket, on CivetWeb behind an event-driven front door
// (replay/server/front_door.h) that holds each connection until its
// request is whole, answers the probes and caps the streams.
//
// Ports: in  HTTP requests (/v1/jobs, /v1/robots, /v1/health, /metrics),
//            WebSocket /v1/stream messages (open, sample);
//        out JSON responses, job artifacts, per-sample targets messages
//            (replay/server/stream_session.h), watchdog messages.
// Called by `egotwin serve` (replay/cli/main.cc), the server tests and the
// stream benchmark.
//
// Every route is a small function reached through a table (http_routes.cc);
// the WebSocket stream is in stream_socket.cc.
// Jobs run on their own worker threads (replay/server/jobs.h); each stream has a
// thread that answers the newest sample and counts the ones it skipped.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "replay/server/jobs.h"

namespace egotwin::replay {

struct ServerOptions {
  std::string listen = "127.0.0.1:8700";  // HOST:PORT; port 0: any free one (see Server::port)
  std::string data_root;                  // job logs are relative to it; empty: the working folder
  std::string state_dir;                  // jobs persist here
  std::string token;                      // non-empty: every request needs "Authorization: Bearer TOKEN"
  int workers = 1;                        // job threads
  std::size_t max_body_bytes = 1 << 20;   // larger requests get 413
  double watchdog_s = 0.25;               // a stream silent this long holds its last safe targets
  int http_threads = 32;                  // CivetWeb's threads for plain requests
  int max_streams = 100;                  // open streams (each holds a thread of its own); beyond: 503
  double header_timeout_s = 2;            // a request head not whole by then: dropped
  std::optional<RayBackend> ray;          // set: export jobs run on a Ray cluster (ray_backend.h)
};

class Server {
 public:
  // Starts listening; throws std::runtime_error when it cannot.
  explicit Server(ServerOptions options);
  ~Server();  // stop()
  int port() const;
  // What the job runner found of an earlier run in the state folder.
  const RestoreReport& restored() const;
  // Stops accepting, closes streams, and lets running jobs finish.
  void stop();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Reads a token file: its first line, trimmed; throws when empty or unreadable.
std::string readTokenFile(const std::string& path);

}  // namespace egotwin::replay
