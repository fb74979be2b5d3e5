// egotwin._core: the replay, audit, render and export commands, and a
// renderer of one robot configuration to NumPy images.
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <nlohmann/json.hpp>

#include "render/egl_context.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "replay/commands/commands.h"
#include "replay/python/bindings.h"
#include "twin/kinematics.h"

namespace egotwin::python {
namespace {

replay::RobotRequest robotRequest(const std::string& robot, const std::string& model_source) {
  replay::RobotRequest r;
  r.robot = robot;
  if (!model_source.empty()) r.model_source = replay::parseChoice<twin::ModelSource>("model_source", model_source);
  return r;
}

// Progress to a Python callable (progress(what, done, total)), with the GIL
// taken for the call only; a Python exception there stops the command.
replay::CommandHooks hooksFor(nb::object progress) {
  replay::CommandHooks hooks;
  if (!progress.is_none())
    hooks.progress = [progress](const std::string& what, std::size_t done, std::size_t total) {
      nb::gil_scoped_acquire acquire;
      progress(what, done, total);
    };
  return hooks;
}

nb::tuple replayLog(const std::string& log, const std::string& from, const std::string& robot,
                    const std::string& model_source, const std::string& mapping, const std::string& hands,
                    const std::string& out, bool physics, bool self_contact, double rate, nb::object progress) {
  replay::ReplayCommand c;
  c.log.log = log;
  c.log.from = from;
  c.robot = robotRequest(robot, model_source);
  c.mapping = mapping;
  c.hands = replay::parseChoice<replay::Hands>("hands", hands);
  c.out = out;
  c.no_physics = !physics;
  c.no_self_contact = !self_contact;
  c.rate = rate;
  std::vector<double> t, q_target, q_achieved, X_target, X_achieved;
  std::vector<std::uint8_t> ik_success;
  std::size_t nq = 0;
  nlohmann::json summary;
  {
    nb::gil_scoped_release release;
    summary = replay::runReplayCommand(c, hooksFor(progress), [&](const replay::ReplayFrame& f) {
      nq = f.q_target.size();
      t.push_back(f.t);
      q_target.insert(q_target.end(), f.q_target.data(), f.q_target.data() + nq);
      q_achieved.insert(q_achieved.end(), f.q_achieved.data(), f.q_achieved.data() + nq);
      for (const auto& s : f.side) {
        X_target.resize(X_target.size() + 16);
        putPose(s.X_HeadWrist_target, X_target.data() + X_target.size() - 16);
        X_achieved.resize(X_achieved.size() + 16);
        putPose(s.X_HeadWrist_achieved, X_achieved.data() + X_achieved.size() - 16);
        ik_success.push_back(s.arm_from_stream && s.ik.ik.success);
      }
    });
  }
  const std::size_t n = t.size();
  return nb::make_tuple(summary.dump(), toNumpy(std::move(t), {n}), toNumpy(std::move(q_target), {n, nq}),
                        toNumpy(std::move(q_achieved), {n, nq}), toNumpy(std::move(X_target), {n, 2, 4, 4}),
                        toNumpy(std::move(X_achieved), {n, 2, 4, 4}), toNumpy(std::move(ik_success), {n, 2}));
}

std::string auditLog(const std::string& log, const std::string& from, const std::string& robot,
                     const std::string& model_source, const std::string& mappings, const std::string& hands,
                     const std::string& out, double rate, nb::object progress) {
  replay::AuditCommand c;
  c.log.log = log;
  c.log.from = from;
  c.robot = robotRequest(robot, model_source);
  c.mappings = mappings;
  c.hands = replay::parseChoice<replay::Hands>("hands", hands);
  c.out = out;
  c.rate = rate;
  nb::gil_scoped_release release;
  return replay::runAuditCommand(c, hooksFor(progress)).dump();
}

std::string renderLog(const std::string& log, const std::string& out, const std::string& robot,
                      const std::string& model_source, const std::string& scene, const std::string& cameras,
                      int every, bool human, double duration, bool video, const std::string& video_codec,
                      nb::object progress) {
  replay::RenderCommand c;
  c.replay.log.log = log;
  c.replay.robot = robotRequest(robot, model_source);
  c.replay.out = out;
  c.scene = scene;
  c.cameras = cameras;
  c.every = every;
  c.human = human;
  c.duration = duration;
  c.no_video = !video;
  c.video_codec = replay::parseChoice<replay::VideoCodecChoice>("video_codec", video_codec);
  nb::gil_scoped_release release;
  return replay::runRenderCommand(c, hooksFor(progress)).dump();
}

std::string exportLogs(const std::vector<std::string>& logs, const std::string& out, const std::string& format,
                       double fps, const std::string& robot, const std::string& model_source,
                       const std::string& cameras, const std::string& embodiment, double duration,
                       const std::string& video_codec, nb::object progress) {
  replay::ExportCommand c;
  c.logs = logs;
  c.out = out;
  c.format = replay::parseChoice<replay::DatasetFormat>("format", format);
  c.fps = fps;
  c.replay.robot = robotRequest(robot, model_source);
  c.cameras = cameras;
  c.embodiment = replay::parseChoice<replay::EmbodimentChoice>("embodiment", embodiment);
  c.duration = duration;
  c.video_codec = replay::parseChoice<replay::VideoCodecChoice>("video_codec", video_codec);
  nb::gil_scoped_release release;
  return replay::runExportCommand(c, hooksFor(progress)).dump();
}

#if EGOTWIN_HAVE_EGL
// One robot drawn from its own cameras at given configurations.
struct Renderer {
  Robot robot;
  std::unique_ptr<render::EglContext> context;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<twin::KinematicsData> data;
  render::Scene scene;
};

void makeRenderer(Renderer* self, const Robot& robot, double lod) {
  nb::gil_scoped_release release;
  auto context = std::make_unique<render::EglContext>();
  render::RendererOptions options;
  options.lod_ratio = lod;
  auto renderer = std::make_unique<render::Renderer>(*context, options);
  auto data = std::make_unique<twin::KinematicsData>(*robot.model);
  twin::forwardKinematics(*robot.model, robot.model->neutralConfiguration(), *data);
  render::Scene scene = render::robotScene(*robot.model, *data);
  new (self) Renderer{robot, std::move(context), std::move(renderer), std::move(data), std::move(scene)};
}

nb::tuple renderView(Renderer& r, const DoubleIn& q, const std::string& camera_name) {
  const twin::RobotModel& m = *r.robot.model;
  const Eigen::VectorXd q_render = configurationOf(m, q, "q");
  int camera = -1;
  std::string names;
  for (std::size_t c = 0; c < m.cameras.size(); ++c) {
    if (m.cameras[c].name == camera_name) camera = static_cast<int>(c);
    names += (c ? ", " : "") + m.cameras[c].name;
  }
  if (camera < 0) throw nb::value_error(("camera: '" + camera_name + "' is not one of " + names).c_str());
  render::RenderedFrame f;
  {
    nb::gil_scoped_release release;
    r.context->makeCurrent();
    twin::forwardKinematics(m, q_render, *r.data);
    render::updateRobotPoses(r.scene, *r.data);
    render::setCameraHousingVisible(r.scene, m, camera, false);
    f = r.renderer->render(r.scene, m.cameras[camera], render::cameraPose(m, *r.data, camera));
    render::setCameraHousingVisible(r.scene, m, camera, true);
  }
  const std::size_t h = f.color.height, w = f.color.width;
  return nb::make_tuple(toNumpy(std::move(f.color.data), {h, w, 3}), toNumpy(std::move(f.depth.data), {h, w}),
                        toNumpy(std::move(f.segmentation.data), {h, w}), r.scene.segment_names);
}
#endif

}  // namespace

void bindCommands(nb::module_& m) {
  m.def("_replay", &replayLog, nb::arg("log"), nb::arg("from_"), nb::arg("robot"), nb::arg("model_source"),
        nb::arg("mapping"), nb::arg("hands"), nb::arg("out"), nb::arg("physics"), nb::arg("self_contact"),
        nb::arg("rate"), nb::arg("progress").none());
  m.def("_audit", &auditLog, nb::arg("log"), nb::arg("from_"), nb::arg("robot"), nb::arg("model_source"),
        nb::arg("mappings"), nb::arg("hands"), nb::arg("out"), nb::arg("rate"), nb::arg("progress").none());
  m.def("_render", &renderLog, nb::arg("log"), nb::arg("out"), nb::arg("robot"), nb::arg("model_source"),
        nb::arg("scene"), nb::arg("cameras"), nb::arg("every"), nb::arg("human"), nb::arg("duration"),
        nb::arg("video"), nb::arg("video_codec"), nb::arg("progress").none());
  m.def("_export", &exportLogs, nb::arg("logs"), nb::arg("out"), nb::arg("format"), nb::arg("fps"),
        nb::arg("robot"), nb::arg("model_source"), nb::arg("cameras"), nb::arg("embodiment"), nb::arg("duration"),
        nb::arg("video_codec"), nb::arg("progress").none());
#if EGOTWIN_HAVE_EGL
  nb::class_<Renderer>(m, "Renderer",
                       "Draws a robot from its own cameras through EGL (Mesa llvmpipe on a CPU), headless.")
      .def("__init__", &makeRenderer, nb::arg("robot"), nb::arg("lod") = 1.0,
           "lod: the share of each mesh's triangles kept (levels of detail)")
      .def("_render", &renderView, nb::arg("q"), nb::arg("camera"));
#endif
}

}  // namespace egotwin::python
