// egotwin-bench render: frames per second of render::Renderer on whatever
// EGL gives (Mesa llvmpipe on a machine without a GPU), RGB + depth +
// segmentation read back each frame, the arm moving between frames.
//
// Top level: r1pro_tesollo on the embedded models: `ego_640x480` (the ego
// camera's HD720 intrinsics halved, cy at 240), `ego_1280x720`,
// `right_wrist` (the 160-degree fisheye, 640x480), and `ours`: ego at
// 640x480 plus both wrist views per frame (fps, triangles per frame).
// `vendor_r1pro.`: the vendor R1 Pro (r1pro_placeholder_base.urdf, about
// 363k triangles) from a camera in front of it (frontView) with the ego
// intrinsics at 640x480 and 1280x720, full meshes and meshoptimizer levels
// of detail (lod_<ratio>).
// `vendor_tesollo.`: the vendor preset r1pro_tesollo (R1 Pro + DG-5F meshes),
// ego plus both wrists per frame, full and at lod 0.1.
// From the same run, on the vendor R1 Pro's full.front_640x480 scene and
// camera: `vendor_r1pro.bare_gl` (the same triangles, one flat shader:
// bare_gl.h), `vendor_r1pro.ours.fps`, `ratio_vs_bare_gl` (ours / bare GL)
// and `vendor_r1pro.mujoco` (MuJoCo's offscreen EGL renderer, through
// tests/bench/peers/render_peers.py in the peers' venv; an error string
// where that venv is absent).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "render/renderer.h"
#include "tests/bench/bare_gl.h"
#include "tests/bench/bench_support.h"
#include "tests/support/test_support.h"

namespace egotwin::bench {
namespace {

using nlohmann::json;

constexpr int kFrames = 20;

twin::CameraDesc scaled(twin::CameraDesc c, int width, int height, double scale) {
  c.fx *= scale;
  c.fy *= scale;
  c.width = width;
  c.height = height;
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  return c;
}

struct View {
  twin::CameraDesc camera;
  int frame = -1;  // model frame of the camera; -1: use link
  int link = -1;   // -1 with frame -1: the fixed pose X_WC
  int model_camera = -1;  // index into model.cameras: its housing is hidden from it
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

// A camera 1.8 m in front of the robot (its +x), 1.1 m up, looking back at
// it and a little down, in optical axes (x right, y down, z forward): the
// whole R1 Pro in view. (zed_link, the head camera's own frame, sits inside
// the vendor head mesh, which hides the rest of the robot from it.)
Eigen::Isometry3d frontView() {
  const Eigen::Vector3d eye(1.8, 0, 1.1), target(0, 0, 0.8);
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, z.cross(x), z;
  X.translation() = eye;
  return X;
}

// Renders the views each frame for kFrames frames (after one warm-up frame,
// which uploads the meshes) while the right arm sweeps.
// MuJoCo rendering the same URDF from the same camera, in the peers' venv
// (EGOTWIN_PEERS_PYTHON, default BUILD/venvs/peers/bin/python).
json mujocoRender(const twin::RobotModel& model, const twin::CameraDesc& camera, const Eigen::Isometry3d& X_WC) {
  const std::string python = peersPython();
  if (!std::ifstream(python)) return {{"error", "no peers venv at " + python + " (tests/bench/peers/make_venv.sh)"}};
  const std::string view =
      (std::filesystem::temp_directory_path() / ("egotwin-mujoco-view-" + std::to_string(::getpid()) + ".json")).string();
  json v = {{"urdf", model.sources.empty() ? "" : model.sources.front()},
            {"width", camera.width}, {"height", camera.height},
            {"fx", camera.fx}, {"fy", camera.fy}, {"cx", camera.cx}, {"cy", camera.cy},
            {"frames", kFrames}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v["X_WC"].push_back(X_WC.matrix()(r, c));
  std::ofstream(view) << v.dump();
  const ScriptJson r = runJsonScript(test::shellQuote(python) + " " +
                                     test::shellQuote(std::string(EGOTWIN_BENCH_SOURCE_DIR) + "/peers/render_peers.py") +
                                     " --view " + test::shellQuote(view));
  std::remove(view.c_str());
  if (r.status == 0 && r.parsed) return r.out;
  return {{"error", "render_peers.py failed (" + std::to_string(r.status) + "): " + r.output.substr(0, 2000)}};
}

json measure(const render::EglContext& context, const twin::RobotModel& model, const std::vector<View>& views,
             const render::RendererOptions& options) {
  render::Renderer renderer(context, options);
  twin::KinematicsData data(model);
  Eigen::VectorXd q = model.neutralConfiguration();
  forwardKinematics(model, q, data);
  render::Scene scene = render::robotScene(model, data);
  std::vector<int> arm;
  if (model.groups.count("right_arm")) arm = model.groups.at("right_arm");
  std::size_t triangles = 0;
  auto frame = [&](int k) {
    for (int c : arm) q[c] = 0.3 * std::sin(0.2 * k + c);
    forwardKinematics(model, q, data);
    render::updateRobotPoses(scene, data);
    triangles = 0;
    for (const View& v : views) {
      const Eigen::Isometry3d X_WC = v.frame >= 0 ? data.X_WF[v.frame] : v.link >= 0 ? data.X_WL[v.link] : v.X_WC;
      if (v.model_camera >= 0) render::setCameraHousingVisible(scene, model, v.model_camera, false);
      renderer.render(scene, v.camera, X_WC);
      if (v.model_camera >= 0) render::setCameraHousingVisible(scene, model, v.model_camera, true);
      triangles += renderer.stats().triangles;
    }
  };
  const auto upload_start = Clock::now();
  frame(0);
  const double first_ms = elapsedUs(upload_start) / 1000;
  const auto start = Clock::now();
  for (int k = 1; k <= kFrames; ++k) frame(k);
  const double seconds = elapsedUs(start) / 1e6;
  return {{"fps", kFrames / seconds},
          {"ms_per_frame", 1000 * seconds / kFrames},
          {"triangles", triangles},
          {"triangles_uploaded", renderer.stats().triangles_uploaded},
          {"first_frame_ms", first_ms}};
}

View modelCamera(const twin::RobotModel& m, const std::string& name) {
  for (std::size_t i = 0; i < m.cameras.size(); ++i)
    if (m.cameras[i].name == name) return {m.cameras[i], m.camera_frame[i], -1, static_cast<int>(i)};
  throw std::runtime_error("render bench: no camera " + name);
}

}  // namespace

json benchRender() {
  std::string why;
  if (!render::eglAvailable(&why)) {
    std::cerr << "egotwin-bench render: EGL unavailable: " << why << "\n";
    return {{"error", "EGL unavailable: " + why}};
  }
  render::EglContext context;
  json out;
  out["gl_renderer"] = context.renderer();
  out["egl_platform"] = context.platform();
  const auto model = test::preset("r1pro_tesollo");
  View ego = modelCamera(*model, "ego"), left = modelCamera(*model, "left_wrist"),
       right = modelCamera(*model, "right_wrist");
  View ego_vga = ego;
  ego_vga.camera = scaled(ego.camera, 640, 480, 0.5);
  const render::RendererOptions full;
  out["ego_640x480"] = measure(context, *model, {ego_vga}, full);
  out["ego_1280x720"] = measure(context, *model, {ego}, full);
  out["right_wrist"] = measure(context, *model, {right}, full);
  out["ours"] = measure(context, *model, {ego_vga, left, right}, full);

  if (test::vendorModels().empty()) {
    std::cerr << "egotwin-bench render: vendor models not found (EGOTWIN_VENDOR_MODELS): no vendor figures\n";
    return out;
  }
  const auto vendor = test::vendorUrdf("galaxea_r1pro/r1pro_placeholder_base.urdf");
  std::size_t triangles = 0;
  for (const auto& visuals : vendor->link_visuals)
    for (const auto& g : visuals)
      if (g.mesh) triangles += g.mesh->triangleCount();
  out["vendor_r1pro"]["model_triangles"] = triangles;
  const View front{ego_vga.camera, -1, -1, -1, frontView()};
  const View front_hd{ego.camera, -1, -1, -1, frontView()};
  for (double ratio : {1.0, 0.25, 0.1}) {
    render::RendererOptions options;
    options.lod_ratio = ratio;
    options.lod_max_error = 0.02;
    const std::string key = ratio == 1 ? "full" : "lod_" + std::to_string(ratio).substr(0, 4);
    out["vendor_r1pro"][key]["front_640x480"] = measure(context, *vendor, {front}, options);
    out["vendor_r1pro"][key]["front_1280x720"] = measure(context, *vendor, {front_hd}, options);
  }
  // The same model, camera pose and resolution as full.front_640x480, drawn
  // by the bare-GL floor (bare_gl.h) and by MuJoCo (the peers bench), in this run.
  {
    const BareGlFigures bare = bareGl(context, *vendor, front.camera, front.X_WC, kFrames);
    const double ours = out["vendor_r1pro"]["full"]["front_640x480"]["fps"];
    out["vendor_r1pro"]["bare_gl"] = {{"fps", bare.fps}, {"triangles", bare.triangles}};
    // The share of the image the robot covers, so a reader sees the view is not empty.
    render::Renderer renderer(context);
    twin::KinematicsData data(*vendor);
    forwardKinematics(*vendor, vendor->neutralConfiguration(), data);
    const render::RenderedFrame f = renderer.render(render::robotScene(*vendor, data), front.camera, front.X_WC);
    const double covered =
        double(std::count_if(f.segmentation.data.begin(), f.segmentation.data.end(), [](auto id) { return id > 0; })) /
        std::max<std::size_t>(1, f.segmentation.data.size());
    out["vendor_r1pro"]["ours"] = {
        {"fps", ours}, {"passes", "color, depth, segmentation"}, {"covered_pixels", covered}};
    out["ratio_vs_bare_gl"] = ours / bare.fps;
    out["vendor_r1pro"]["mujoco"] = mujocoRender(*vendor, front.camera, front.X_WC);
  }
  const auto tesollo = test::preset("r1pro_tesollo", twin::ModelSource::kVendor);
  View vego = modelCamera(*tesollo, "ego"), vleft = modelCamera(*tesollo, "left_wrist"),
       vright = modelCamera(*tesollo, "right_wrist");
  vego.camera = scaled(vego.camera, 640, 480, 0.5);
  for (double ratio : {1.0, 0.1}) {
    render::RendererOptions options;
    options.lod_ratio = ratio;
    options.lod_max_error = 0.02;
    const std::string key = ratio == 1 ? "full" : "lod_0.10";
    out["vendor_tesollo"][key] = measure(context, *tesollo, {vego, vleft, vright}, options);
    out["vendor_tesollo"][key]["right_wrist"] = measure(context, *tesollo, {vright}, options);
  }
  return out;
}

}  // namespace egotwin::bench
