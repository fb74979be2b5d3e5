// Private to replay/server/: what the HTTP routes (http_routes.cc), the
// live stream (stream_socket.cc) and the server's start and stop
// (server.cc) share: the request and response values, one stream's state,
// and Server::Impl with its CivetWeb callbacks.
#pragma once

#include <civetweb.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/server/foxglove_live.h"
#include "replay/server/front_door.h"
#include "replay/server/jobs.h"
#include "replay/server/server.h"
#include "replay/server/stream_session.h"

namespace egotwin::replay {

struct HttpRequest {
  std::string method;
  std::vector<std::string> params;  // the pattern's {} segments, then the * rest
  std::string body;
  std::string content_type;  // the Content-Type header, "" when absent
};

struct HttpResponse {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
  std::string file;  // non-empty: send this file instead of body
};

HttpResponse textResponse(int status, std::string body, std::string content_type);
HttpResponse jsonResponse(int status, const nlohmann::json& j);
HttpResponse errorResponse(int status, const std::string& why);

// One WebSocket stream: the civetweb thread parks the newest sample, the
// stream's own thread answers it (and counts the ones it replaced).
struct StreamConnection {
  mg_connection* conn = nullptr;
  std::mutex m;
  std::condition_variable cv;
  std::optional<StreamSample> pending;
  std::chrono::steady_clock::time_point pending_at;
  std::size_t dropped = 0, dropped_total = 0, answered = 0;
  bool closed = false;
  std::shared_ptr<StreamSession> session;
  double watchdog_s = 0.25;
  // Rendered frames: every frame_every-th answer (0: none), these cameras.
  int frame_every = 0;
  std::vector<std::string> frame_cameras;
  int jpeg_quality = 80;
  int foxglove_stream = 0;  // its number on the Foxglove connection (foxglove_live.h); 0: not yet open
  std::thread worker;
};

struct Server::Impl {
  ServerOptions options;
  // Declared before the jobs, so that it outlives them (a running job shows there).
  std::unique_ptr<FoxgloveLive> foxglove;
  std::unique_ptr<JobRunner> jobs;
  mg_context* ctx = nullptr;
  std::unique_ptr<FrontDoor> front;
  int port = 0;
  std::mutex rigs_mutex;
  std::map<std::string, std::shared_ptr<const StreamRig>> rigs;  // by robot + "|" + mapping
  std::mutex metrics_mutex;
  std::map<int, std::size_t> requests_by_status;
  std::atomic<std::size_t> streams_open{0}, samples_answered{0}, samples_dropped{0}, watchdog_trips{0};
  std::atomic<double> latency_sum_s{0};
  bool stopped = false;

  using RouteFn = HttpResponse (Impl::*)(const HttpRequest&);
  struct Route {
    const char* method;
    const char* pattern;
    RouteFn fn;
  };
  static const Route kRoutes[];

  HttpResponse health(const HttpRequest&);
  HttpResponse openapi(const HttpRequest&);
  HttpResponse metrics(const HttpRequest&);
  HttpResponse robots(const HttpRequest&);
  HttpResponse listJobs(const HttpRequest&);
  HttpResponse submitJob(const HttpRequest&);
  HttpResponse getJob(const HttpRequest&);
  HttpResponse cancelJob(const HttpRequest&);
  HttpResponse getArtifact(const HttpRequest&);

  // The bearer token in the Authorization header; for Foxglove, whose
  // browser client sends no headers, also `?token=` in the URL.
  bool authorized(const mg_connection* conn, bool query_token = false) const;
  // /readyz: job workers there and the state folder writable.
  bool ready(std::string& why) const;
  int handleHttp(mg_connection* conn);
  void send(mg_connection* conn, const HttpResponse& r);

  std::shared_ptr<const StreamRig> rig(const std::string& robot, const std::string& mapping,
                                       const std::string& calibration);
  void streamMessage(StreamConnection& s, const std::string& text);
  void streamLoop(StreamConnection& s);
  void sendFrames(StreamConnection& s, const StreamTargets& t);
  static void sendText(StreamConnection& s, const nlohmann::json& j);
};

// CivetWeb's callbacks; `data` is the Server::Impl.
int onHttp(mg_connection* conn, void* data);
int onWsConnect(const mg_connection* conn, void* data);
void onWsReady(mg_connection* conn, void* data);
int onWsData(mg_connection* conn, int bits, char* data, size_t len, void* cb);
void onWsClose(const mg_connection* conn, void* data);
int onFoxgloveConnect(const mg_connection* conn, void* data);
void onFoxgloveReady(mg_connection* conn, void* data);
int onFoxgloveData(mg_connection* conn, int bits, char* data, size_t len, void* cb);
void onFoxgloveClose(const mg_connection* conn, void* data);

}  // namespace egotwin::replay
