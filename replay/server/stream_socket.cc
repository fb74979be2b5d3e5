// The live stream: one WebSocket per teleop session, a thread each that
// answers the newest sample, a watchdog, and optional rendered frames.
#include <algorithm>
#include <thread>
#include <exception>
#include <filesystem>

#include "replay/log/assets.h"
#include "replay/server/server_impl.h"
#include "twin/base64.h"
#if EGOTWIN_HAVE_EGL
#include "render/image.h"

#include "render/egl_context.h"
#include "replay/dataset/render_job.h"
#endif

namespace egotwin::replay {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// `calibration`: a name in assets/calibration ("" the shipped quest_r1pro).
std::shared_ptr<const StreamRig> Server::Impl::rig(const std::string& robot, const std::string& mapping,
                                                   const std::string& calibration) {
  const std::string key = robot + "|" + mapping + "|" + calibration;
  std::string file;
  if (!calibration.empty()) {
    file = findAssetsDir() + "/calibration/" + calibration + ".yaml";
    if (!std::filesystem::exists(file))
      throw std::invalid_argument("calibration: no '" + calibration + "' in the server's calibrations");
  }
  std::lock_guard<std::mutex> lock(rigs_mutex);
  auto& r = rigs[key];
  if (!r) {
    // Loading a robot is deep work (URDF, meshes, collision pieces); CivetWeb's
    // connection threads have small stacks (an AddressSanitizer build overflows
    // them), so it runs on a thread of its own, with the default stack.
    std::exception_ptr failed;
    std::thread loader([&] {
      try {
        r = buildStreamRig(robot, mapping, file);
      } catch (...) {
        failed = std::current_exception();
      }
    });
    loader.join();
    if (failed) std::rethrow_exception(failed);
  }
  return r;
}

void Server::Impl::sendText(StreamConnection& s, const json& j) {
  const std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  mg_websocket_write(s.conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
}

void Server::Impl::streamMessage(StreamConnection& s, const std::string& text) {
  const Clock::time_point received = Clock::now();
  json m;
  try {
    m = json::parse(text);
    if (!m.is_object() || !m.contains("type") || !m["type"].is_string())
      throw std::invalid_argument("expected {\"type\": \"open\"|\"sample\", ...}");
    const std::string type = m["type"];
    if (type == "open") {
      if (s.session) throw std::invalid_argument("open: the stream is open already");
      for (const char* f : {"robot", "mapping", "calibration"})
        if (m.contains(f) && !m[f].is_string()) throw std::invalid_argument(std::string(f) + ": expected a string");
      const std::string robot = m.value("robot", "r1pro_tesollo"), mapping = m.value("mapping", ""),
                        calibration = m.value("calibration", "");
      for (const std::string& name : {robot, mapping, calibration})
        if (name.find('/') != std::string::npos || name.find("..") != std::string::npos)
          throw std::invalid_argument("robot, mapping and calibration are preset names, not paths");
      auto session = std::make_shared<StreamSession>(rig(robot, mapping, calibration));
      if (m.contains("filter")) {
        // {"min_cutoff": Hz, "beta": s/rad, "d_cutoff": Hz}, each optional.
        const auto& f = m["filter"];
        if (!f.is_object()) throw std::invalid_argument("filter: expected {\"min_cutoff\", \"beta\", \"d_cutoff\"}");
        retarget::OneEuroOptions o;
        for (const auto& [key, value] : f.items()) {
          if (!value.is_number()) throw std::invalid_argument("filter." + key + ": expected a number");
          if (key == "min_cutoff") o.min_cutoff = value.get<double>();
          else if (key == "beta") o.beta = value.get<double>();
          else if (key == "d_cutoff") o.d_cutoff = value.get<double>();
          else throw std::invalid_argument("filter." + key + ": unknown; expected min_cutoff, beta, d_cutoff");
        }
        session->setFilter(o);  // throws std::invalid_argument for values out of range
      }
      if (m.contains("repair")) {
        if (!m["repair"].is_boolean()) throw std::invalid_argument("repair: expected true or false");
        if (m["repair"].get<bool>()) {
          // The map's own repair: block where it has one.
          const retarget::HandMap* map = session->rig().teleop->map(twin::HandSide::kRight);
          if (!map) map = session->rig().teleop->map(twin::HandSide::kLeft);
          const auto& own = map ? map->config().repair : std::optional<twin::PoseRepairOptions>{};
          session->setRepair(own.value_or(twin::PoseRepairOptions{}));
        }
      }
      double watchdog = options.watchdog_s;
      if (m.contains("watchdog_ms")) {
        if (!m["watchdog_ms"].is_number() || m["watchdog_ms"].get<double>() <= 0)
          throw std::invalid_argument("watchdog_ms: expected a positive number");
        watchdog = m["watchdog_ms"].get<double>() / 1000;
      }
      int frame_every = 0, quality = 80;
      std::vector<std::string> frame_cameras;
      if (m.contains("frames")) {
        // {"every": N answers, "cameras": [names], "quality": JPEG 1-100}
        const auto& f = m["frames"];
        if (!f.is_object() || !f.contains("every") || !f["every"].is_number_integer() || f["every"].get<int>() < 1)
          throw std::invalid_argument("frames: expected {\"every\": N >= 1, \"cameras\": [...], \"quality\": 1-100}");
        frame_every = f["every"].get<int>();
        if (f.contains("cameras")) {
          if (!f["cameras"].is_array()) throw std::invalid_argument("frames.cameras: expected a list of camera names");
          for (const auto& c : f["cameras"]) {
            if (!c.is_string()) throw std::invalid_argument("frames.cameras: expected a list of camera names");
            frame_cameras.push_back(c.get<std::string>());
          }
        }
        if (f.contains("quality")) {
          if (!f["quality"].is_number_integer() || f["quality"].get<int>() < 1 || f["quality"].get<int>() > 100)
            throw std::invalid_argument("frames.quality: expected an integer 1-100");
          quality = f["quality"].get<int>();
        }
        std::string valid;
        for (const auto& c : session->rig().model->cameras) valid += (valid.empty() ? "" : ", ") + c.name;
        for (const auto& name : frame_cameras) {
          const auto& cams = session->rig().model->cameras;
          if (std::none_of(cams.begin(), cams.end(), [&](const twin::CameraDesc& c) { return c.name == name; }))
            throw std::invalid_argument("frames.cameras: no camera '" + name + "'; the robot's: " + valid);
        }
#if !EGOTWIN_HAVE_EGL
        throw std::invalid_argument("frames: this server was built without EGL");
#endif
      }
      {
        std::lock_guard<std::mutex> lock(s.m);
        s.session = session;
        s.watchdog_s = watchdog;
        s.frame_every = frame_every;
        s.frame_cameras = frame_cameras;
        s.jpeg_quality = quality;
      }
      {
        std::lock_guard<std::mutex> lock(s.m);
        s.foxglove_stream = foxglove->addStream(session->rig().model);
      }
      sendText(s, {{"type", "opened"},
                   {"robot", session->rig().model->name},
                   {"mapping", session->rig().mapping},
                   {"joints", session->jointNames()},
                   {"watchdog_ms", watchdog * 1000}});
      s.cv.notify_all();
    } else if (type == "sample") {
      if (!s.session) throw std::invalid_argument("sample before open");
      StreamSample sample = parseStreamSample(m);
      std::lock_guard<std::mutex> lock(s.m);
      if (s.pending) ++s.dropped;  // the newest sample wins
      s.pending = std::move(sample);
      s.pending_at = received;
      s.cv.notify_all();
    } else {
      throw std::invalid_argument("type: '" + type + "' is not open or sample");
    }
  } catch (const std::exception& e) {
    sendText(s, {{"type", "error"}, {"error", e.what()}});
  }
}

// The targets drawn from the robot's cameras (no scene, skeletons on), each
// as {"type": "frame", "t", "camera", "width", "height", "jpeg": base64}.
// The renderer and its EGL context live on the stream's own thread, made at
// its first frame; rendering holds that stream's answers back meanwhile
// (samples arriving then are dropped and counted, as ever).
void Server::Impl::sendFrames(StreamConnection& s, const StreamTargets& t) {
#if EGOTWIN_HAVE_EGL
  struct Frames {
    std::unique_ptr<render::EglContext> context;
    std::unique_ptr<FrameRenderer> renderer;
    std::string failed;
  };
  thread_local std::map<const StreamConnection*, Frames> per_stream;
  Frames& f = per_stream[&s];
  if (!f.failed.empty()) return;
  try {
    if (!f.renderer) {
      std::string why;
      if (!render::eglAvailable(&why)) throw std::runtime_error("EGL unavailable: " + why);
      f.context = std::make_unique<render::EglContext>();
      FrameRenderOptions o;
      o.cameras = s.frame_cameras;
      o.passes.depth = o.passes.segmentation = false;
      f.renderer = std::make_unique<FrameRenderer>(s.session->rig().model, *f.context, nullptr, o);
    }
    f.context->makeCurrent();
    ReplayFrame frame;
    frame.index = s.answered;
    frame.t = t.t;
    frame.q_target = frame.q_achieved = t.q;
    TimelineFrame input;
    RenderedViews views;
    f.renderer->render(frame, input, views);
    for (std::size_t c = 0; c < views.robot.size(); ++c) {
      const std::string jpeg = render::encodeJpeg(views.robot[c].color, s.jpeg_quality);
      const std::string& camera = f.renderer->cameras()[c]->name;
      sendText(s, {{"type", "frame"},
                   {"t", t.t},
                   {"camera", camera},
                   {"width", views.robot[c].color.width},
                   {"height", views.robot[c].color.height},
                   {"jpeg", twin::base64Encode(jpeg)}});
      foxglove->publishImage(s.foxglove_stream, camera, jpeg);
    }
  } catch (const std::exception& e) {
    f.failed = e.what();
    sendText(s, {{"type", "error"}, {"error", std::string("frames: ") + e.what() + "; no more frames on this stream"}});
  }
#else
  (void)s;
  (void)t;
#endif
}

void Server::Impl::streamLoop(StreamConnection& s) {
  std::optional<json> safe;  // the last targets without a collision
  Clock::time_point last_sample = Clock::now();
  bool holding = false;
  std::unique_lock<std::mutex> lock(s.m);
  while (!s.closed) {
    if (!s.session) {
      s.cv.wait(lock, [&] { return s.closed || s.session; });
      last_sample = Clock::now();
      continue;
    }
    const auto deadline = last_sample + std::chrono::duration<double>(s.watchdog_s);
    if (!s.cv.wait_until(lock, deadline, [&] { return s.closed || s.pending.has_value(); })) {
      if (!holding) {
        holding = true;
        ++watchdog_trips;
        json w = {{"type", "watchdog"},
                  {"holding", true},
                  {"silent_ms", std::chrono::duration<double, std::milli>(Clock::now() - last_sample).count()},
                  {"targets", safe ? *safe : json()}};
        lock.unlock();
        sendText(s, w);
        lock.lock();
      }
      last_sample = Clock::now();  // wait another period before checking again
      continue;
    }
    if (s.closed) break;
    const StreamSample sample = *s.pending;
    const Clock::time_point received = s.pending_at;
    s.pending.reset();
    const std::size_t dropped = s.dropped;
    s.dropped_total += dropped;
    s.dropped = 0;
    const std::size_t dropped_total = s.dropped_total;
    lock.unlock();
    const StreamTargets& t = s.session->step(sample);
    json out = s.session->targetsJson(t);
    out["type"] = "targets";
    out["t"] = t.t;
    const twin::RobotModel& m = *s.session->rig().model;
    for (int side = 0; side < 2; ++side) {
      const char* name = side == 0 ? "left" : "right";
      if (!t.arm_tracked[side]) {
        out["ik"][name] = nullptr;
        continue;
      }
      const auto& r = t.ik[side];
      out["ik"][name] = {{"success", r.ik.success},
                         {"position_error_m", r.ik.position_error},
                         {"orientation_error_rad", r.ik.orientation_error},
                         {"iterations", r.ik.iterations},
                         {"held", r.held},
                         {"rate_limited", r.rate_limited}};
    }
    out["clamped"] = t.clamped;
    if (!t.refused.empty()) out["refused"] = t.refused;
    out["collisions"] = json::array();
    for (const auto& c : t.collisions)
      out["collisions"].push_back({{"a", m.link_name[c.link_a]}, {"b", m.link_name[c.link_b]}, {"depth", -c.distance}});
    if (t.collisions.empty()) safe = {{"t", t.t}, {"arm_q", out["arm_q"]}, {"hand_q", out["hand_q"]}};
    out["safe"] = t.collisions.empty();
    if (s.session->repairing())
      out["repair"] = {{"changed", t.repair.changed},
                       {"failed", t.repair.failed},
                       {"max_joint_change_rad", t.repair.max_joint_change},
                       {"deepest_after_m", t.repair.deepest_after}};
    out["dropped"] = dropped;
    out["dropped_total"] = dropped_total;
    if (holding) out["resumed"] = true;
    holding = false;
    const double latency = std::chrono::duration<double>(Clock::now() - received).count();
    out["latency_ms"] = latency * 1000;
    sendText(s, out);
    foxglove->publish(s.foxglove_stream, t.q, t.collisions);
    if (s.frame_every > 0 && s.answered % static_cast<std::size_t>(s.frame_every) == 0) sendFrames(s, t);
    samples_answered += 1;
    samples_dropped += dropped;
    for (double expected = latency_sum_s.load(); !latency_sum_s.compare_exchange_weak(expected, expected + latency);) {
    }
    lock.lock();
    ++s.answered;
    last_sample = Clock::now();
  }
}

int onWsConnect(const mg_connection* conn, void* data) {
  auto* impl = static_cast<Server::Impl*>(data);
  return impl->authorized(conn) ? 0 : 1;  // non-zero refuses the upgrade
}

void onWsReady(mg_connection* conn, void* data) {
  auto* impl = static_cast<Server::Impl*>(data);
  auto* s = new StreamConnection;
  s->conn = conn;
  s->watchdog_s = impl->options.watchdog_s;
  mg_set_user_connection_data(conn, s);
  ++impl->streams_open;
  s->worker = std::thread([impl, s] { impl->streamLoop(*s); });
}

int onWsData(mg_connection* conn, int bits, char* data, size_t len, void* cb) {
  auto* impl = static_cast<Server::Impl*>(cb);
  auto* s = static_cast<StreamConnection*>(mg_get_user_connection_data(conn));
  const int opcode = bits & 0xf;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (!s || opcode != MG_WEBSOCKET_OPCODE_TEXT) return 1;
  if (len > impl->options.max_body_bytes) {
    Server::Impl::sendText(*s, {{"type", "error"}, {"error", "message too large"}});
    return 1;
  }
  impl->streamMessage(*s, std::string(data, len));
  return 1;
}

void onWsClose(const mg_connection* conn, void* data) {
  auto* impl = static_cast<Server::Impl*>(data);
  auto* s = static_cast<StreamConnection*>(mg_get_user_connection_data(conn));
  if (!s) return;
  {
    std::lock_guard<std::mutex> lock(s->m);
    s->closed = true;
  }
  s->cv.notify_all();
  if (s->worker.joinable()) s->worker.join();
  if (s->foxglove_stream) impl->foxglove->removeStream(s->foxglove_stream);
  --impl->streams_open;
  delete s;
}

int onFoxgloveConnect(const mg_connection* conn, void* data) {
  auto* impl = static_cast<Server::Impl*>(data);
  const mg_request_info* info = mg_get_request_info(conn);
  // Only Foxglove's subprotocol is spoken here.
  const bool foxglove = info && info->acceptedWebSocketSubprotocol &&
                        std::string(info->acceptedWebSocketSubprotocol) == kFoxgloveSubprotocol;
  return foxglove && impl->authorized(conn, true) ? 0 : 1;
}

void onFoxgloveReady(mg_connection* conn, void* data) {
  auto* impl = static_cast<Server::Impl*>(data);
  ++impl->streams_open;
  impl->foxglove->connected(conn);
}

int onFoxgloveData(mg_connection* conn, int bits, char* data, size_t len, void* cb) {
  auto* impl = static_cast<Server::Impl*>(cb);
  const int opcode = bits & 0xf;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (opcode == MG_WEBSOCKET_OPCODE_TEXT && len <= impl->options.max_body_bytes)
    impl->foxglove->received(conn, std::string_view(data, len));
  return 1;  // binary client messages (client publishing) are not taken, and ignored
}

void onFoxgloveClose(const mg_connection* conn, void* data) {
  auto* impl = static_cast<Server::Impl*>(data);
  impl->foxglove->disconnected(conn);
  --impl->streams_open;
}

}  // namespace egotwin::replay
