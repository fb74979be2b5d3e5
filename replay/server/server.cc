#include "replay/server/server.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "replay/server/server_impl.h"

namespace egotwin::replay {

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.options = std::move(options);
  JobRunnerOptions jo;
  jo.state_dir = im.options.state_dir;
  jo.data_root = im.options.data_root;
  jo.workers = im.options.workers;
  jo.ray = im.options.ray;
  im.foxglove = std::make_unique<FoxgloveLive>();
  jo.foxglove = im.foxglove.get();
  im.jobs = std::make_unique<JobRunner>(jo);
  // CivetWeb on loopback, reached only through the front door: whole
  // requests only, so its threads never wait on a slow client; one thread
  // per stream beyond those for plain requests (the door caps the streams).
  mg_init_library(MG_FEATURES_WEBSOCKET);
  const std::string threads = std::to_string(im.options.http_threads + im.options.max_streams + 1);
  const char* config[] = {"listening_ports", "127.0.0.1:0", "num_threads", threads.c_str(),
                          "enable_directory_listing", "no", "request_timeout_ms", "30000",
                          "websocket_timeout_ms", "3600000", "tcp_nodelay", "1", nullptr};
  mg_callbacks callbacks{};
  im.ctx = mg_start(&callbacks, &im, config);
  if (!im.ctx) {
    im.jobs->drain();
    throw std::runtime_error("cannot start the HTTP backend on loopback");
  }
  mg_set_request_handler(im.ctx, "/", onHttp, &im);
  mg_set_websocket_handler(im.ctx, "/v1/stream", onWsConnect, onWsReady, onWsData, onWsClose, &im);
  // Foxglove connects to ws://host:port/ offering its subprotocol.
  static const char* foxglove_protocols[] = {kFoxgloveSubprotocol};
  static mg_websocket_subprotocols foxglove{1, foxglove_protocols};
  mg_set_websocket_handler_with_subprotocols(im.ctx, "/$", &foxglove, onFoxgloveConnect, onFoxgloveReady,
                                             onFoxgloveData, onFoxgloveClose, &im);
  mg_server_port ports[4];
  const int n = mg_get_server_ports(im.ctx, 4, ports);
  FrontDoorOptions door;
  door.listen = im.options.listen;
  door.backend_port = n > 0 ? ports[0].port : 0;
  door.head_timeout_s = im.options.header_timeout_s;
  door.max_body_bytes = im.options.max_body_bytes;
  door.max_streams = im.options.max_streams;
  door.ready = [&im](std::string& why) { return im.ready(why); };
  try {
    im.front = std::make_unique<FrontDoor>(door);
  } catch (...) {
    mg_stop(im.ctx);
    im.ctx = nullptr;
    im.jobs->drain();
    throw;
  }
  im.port = im.front->port();
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->port; }

const RestoreReport& Server::restored() const { return impl_->jobs->restored(); }

void Server::stop() {
  Impl& im = *impl_;
  if (im.stopped) return;
  im.stopped = true;
  if (im.front) im.front->stop();
  if (im.ctx) mg_stop(im.ctx);
  im.ctx = nullptr;
  im.jobs->drain();
}

bool Server::Impl::ready(std::string& why) const {
  if (options.workers <= 0) {
    why = "no job workers (--workers 0): jobs are queued, not run";
    return false;
  }
  // The data root can be listed (it may have gone, or lost its permissions).
  std::error_code ec;
  std::filesystem::directory_iterator root(options.data_root.empty() ? "." : options.data_root, ec);
  if (ec) {
    why = "the data root " + options.data_root + " cannot be read: " + ec.message();
    return false;
  }
  // The state folder takes a file: a probe written and removed.
  const std::string probe = (options.state_dir.empty() ? std::string(".") : options.state_dir) + "/.readyz-probe";
  std::ofstream out(probe, std::ios::trunc);
  out << "ok";
  out.close();
  if (!out) {
    why = "the state folder " + options.state_dir + " takes no file";
    return false;
  }
  std::remove(probe.c_str());
  return true;
}

std::string readTokenFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the token file");
  std::string line;
  std::getline(in, line);
  const auto first = line.find_first_not_of(" \t\r\n");
  const auto last = line.find_last_not_of(" \t\r\n");
  if (first == std::string::npos) throw std::runtime_error(path + ": the token file's first line is empty");
  return line.substr(first, last - first + 1);
}

}  // namespace egotwin::replay
