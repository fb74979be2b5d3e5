// Rendering a replay: every N-th frame of a replayed log drawn from the
// robot's cameras (RGB, metric depth, segmentation), with the Ego-Pi
// finger skeletons, and optionally the human embodiment (the human hand
// model at the same place, no robot) from the same cameras.
//
// Ports: in  a Replay and its Timeline, a task scene, an EGL context,
//            RenderJobOptions;
//        out per camera and frame PNGs (colour, 16-bit depth in mm,
//            segmentation), an MP4 per camera, the camera files (OpenCV
//            YAML), summary.json; each file written under a temporary name
//            and renamed when whole.
// Called by `egotwin render`, `egotwin demo` and the dataset export (which
// takes the frames through FrameRenderer instead of files).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/renderer.h"
#include "render/skeleton_overlay.h"
#include "replay/dataset/dataset_choices.h"
#include "replay/pipeline/replay_engine.h"
#include "replay/log/timeline.h"
#include "retarget/hand_skeleton.h"
#include "twin/task_scene.h"

namespace egotwin::replay {

// The human demonstration's own video (an EgoDex episode's MP4 beside its
// HDF5): from the head camera, so it stands in for the rendered human hand
// model in that camera's human view, warped from the video's intrinsics to
// the camera's (the same centre of projection, another pinhole).
struct HumanVideo {
  std::string path;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // px, the video's pinhole intrinsics
  double fps = 30;      // Hz: frame k shows log time start_s + k / fps
  double start_s = 0;   // s
  std::string camera = "ego";  // the robot camera it stands in for
};

// The log's own video, where its metadata names one that exists and gives
// its intrinsics (the EgoDex importer records `video`, `camera_intrinsic`
// and `rate_hz`).
std::optional<HumanVideo> humanVideoOf(const TeleopLog& log);

struct FrameRenderOptions {
  std::vector<std::string> cameras;  // the robot config's camera names; empty: every camera
  bool skeleton = true;              // the finger skeleton overlay on colour images
  bool human = false;                // also the human embodiment
  double human_hand_length = 0.19;   // m, of the human hand model drawn
  std::optional<HumanVideo> human_video;  // with human: that camera's human view from the video
  render::RenderPasses passes;       // colour, depth, segmentation
  render::RendererOptions renderer;
  render::OverlayStyle overlay;
};

// One frame's images, per camera in the order of cameras().
struct RenderedViews {
  std::vector<render::RenderedFrame> robot;
  std::vector<render::Image> human;  // colour only; empty without options.human
};

// The per-frame part, kept for the dataset export: builds the scene once
// (robot, task objects, human hand capsules) and draws a replay frame.
class FrameRenderer {
 public:
  // Throws std::invalid_argument naming the valid cameras for an unknown one.
  FrameRenderer(std::shared_ptr<const twin::RobotModel> model, const render::EglContext& context,
                const twin::TaskScene* scene, FrameRenderOptions options);
  ~FrameRenderer();

  const std::vector<const twin::CameraDesc*>& cameras() const { return cameras_; }
  const FrameRenderOptions& options() const { return options_; }

  // The replay frame's achieved pose; the human hands from the timeline
  // frame's glove angles (or keypoints, for keypoint streams) at the robot
  // hands' target palm poses.
  void render(const ReplayFrame& frame, const TimelineFrame& input, RenderedViews& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<const twin::CameraDesc*> cameras_;
  FrameRenderOptions options_;
};

struct RenderJobOptions {
  FrameRenderOptions frame;
  int every = 1;           // render frames 0, N, 2N, ...
  bool video = true;       // an MP4 per camera (and per embodiment)
  VideoCodecChoice video_codec = VideoCodecChoice::kAuto;  // replay/dataset/video_writer.h
  bool images = true;      // PNGs per frame
  // Every replayed frame, rendered or not (the MCAP output's robot).
  std::function<void(const ReplayFrame&)> on_replayed;
  // Every rendered frame's views, per camera in FrameRenderer::cameras() order.
  std::function<void(const ReplayFrame&, const std::vector<const twin::CameraDesc*>&, const RenderedViews&)>
      on_rendered;
};

// Replays the timeline (the replay's model is `model`), renders every options.every-th frame and writes
// the files under out_dir (created if needed). `progress(done, total)` is
// called after each rendered frame. Returns the summary written to
// summary.json (frames, cameras, files, seconds, frames per second, the
// GL renderer).
nlohmann::json runRenderJob(std::shared_ptr<const twin::RobotModel> model, Replay& replay, const Timeline& timeline,
                            const twin::TaskScene* scene, const render::EglContext& context,
                            const RenderJobOptions& options, const std::string& out_dir,
                            const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace egotwin::replay
