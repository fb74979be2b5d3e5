#include "replay/dataset/render_job.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "replay/dataset/video_writer.h"
#include "retarget/fingertip_retarget.h"
#include "retarget/xr_frames.h"
#include "twin/atomic_file.h"
#include "twin/human_hand.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using twin::HandSide;

namespace {

constexpr twin::Rgba kSkin = {0.86f, 0.70f, 0.58f, 1.0f};
constexpr HandSide kSides[] = {HandSide::kLeft, HandSide::kRight};

render::Shape shapeOf(twin::GeometryKind kind) {
  switch (kind) {
    case twin::GeometryKind::kBox: return render::Shape::kBox;
    case twin::GeometryKind::kSphere: return render::Shape::kSphere;
    case twin::GeometryKind::kCylinder: return render::Shape::kCylinder;
    case twin::GeometryKind::kMesh: break;
  }
  return render::Shape::kMesh;
}

// The image's own pixels as an RGB cv::Mat (no copy: drawing on it draws on the image).
cv::Mat rgbView(render::Image& image) { return cv::Mat(image.height, image.width, CV_8UC3, image.data.data()); }

// A cylinder item between two points (the unit cylinder runs along z).
Eigen::Isometry3d between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a).toRotationMatrix();
  X.translation() = 0.5 * (a + b);
  return X;
}

}  // namespace

struct FrameRenderer::Impl {
  std::shared_ptr<const twin::RobotModel> model;
  render::Renderer renderer;
  render::Scene scene;
  std::size_t robot_items = 0;  // items [0, robot_items) are the robot's
  twin::KinematicsData achieved, target;
  std::vector<int> camera_index;  // into model->cameras
  // Per side (left, right): the robot hand's skeleton, the human wrist frame's axes in its palm
  // frame (as the fingertip retargeter builds them), and the human hand's
  // capsule items in the scene.
  std::array<std::optional<retarget::RobotHandSkeleton>, 2> robot_hand;
  std::array<int, 2> palm{-1, -1};
  std::array<Eigen::Matrix3d, 2> R_PalmWrist;
  std::array<std::vector<std::size_t>, 2> human_items;
  twin::HumanHandModel human_model;
  int head_frame = -1;
  // The human video, read forward frame by frame as the replay goes.
  cv::VideoCapture video;
  long video_frame = -1;  // the index of `video_image`
  cv::Mat video_image;    // BGR

  Impl(std::shared_ptr<const twin::RobotModel> m, const render::EglContext& context, const FrameRenderOptions& o)
      : model(std::move(m)),
        renderer(context, o.renderer),
        achieved(*model),
        target(*model),
        human_model(twin::standardHumanHand(o.human_hand_length)) {}

  // The video's frame for log time t, warped to `camera`; false past its end.
  bool videoView(const HumanVideo& v, const twin::CameraDesc& camera, double t, render::Image& out) {
    const long k = std::lround((t - v.start_s) * v.fps);
    if (k < 0) return false;
    if (k < video_frame) {
      video.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(k));
      video_frame = k - 1;
    }
    while (video_frame < k) {
      if (!video.read(video_image)) return false;
      ++video_frame;
    }
    // Target pixel u_c = K_c K_v^-1 u_v: one centre of projection, two pinholes.
    Eigen::Matrix3d K_c;
    K_c << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1;
    const Eigen::Matrix3d homography = K_c * v.K.inverse();
    cv::Mat M(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M.at<double>(r, c) = homography(r, c);
    cv::Mat warped;
    cv::warpPerspective(video_image, warped, M, cv::Size(camera.width, camera.height), cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT);
    out.width = camera.width;
    out.height = camera.height;
    out.channels = 3;
    out.data.resize(static_cast<std::size_t>(camera.width) * camera.height * 3);
    cv::Mat rgb(camera.height, camera.width, CV_8UC3, out.data.data());
    cv::cvtColor(warped, rgb, cv::COLOR_BGR2RGB);
    return true;
  }

  // The human hand's keypoints in the world for this frame, if it has any.
  std::optional<twin::HandKeypoints> humanKeypoints(const TimelineFrame& in, int s) const {
    const HandSide side = kSides[s];
    const auto keypoint_stream = side == HandSide::kLeft ? LogStream::kKeypointsLeft : LogStream::kKeypointsRight;
    const auto glove_stream = side == HandSide::kLeft ? LogStream::kGloveLeft : LogStream::kGloveRight;
    twin::HandKeypoints k;
    if (in.isValid(keypoint_stream) && head_frame >= 0) {
      // Keypoint streams are in the headset frame (OpenXR axes), which the
      // twin puts at its head frame (robot axes).
      const Eigen::Isometry3d& X_WHead = achieved.X_WF[head_frame];
      const Eigen::Matrix3d R_HeadXr = retarget::robotFromOpenXr();
      for (int i = 0; i < 21; ++i) k[i] = X_WHead * (R_HeadXr * in.keypoints[s][i]);
      return k;
    }
    if (!in.isValid(glove_stream) || palm[s] < 0) return std::nullopt;
    std::array<double, 20> glove;
    for (int i = 0; i < 20; ++i) glove[i] = in.glove[s][i];
    const twin::HandKeypoints k_Wrist =
        twin::humanHandKeypoints(human_model, twin::manusToAnatomical(glove, side), side);
    // The human wrist frame placed on the robot hand's palm at its target pose.
    Eigen::Isometry3d X_WWrist = target.X_WL[palm[s]];
    X_WWrist.linear() = X_WWrist.linear() * R_PalmWrist[s];
    for (int i = 0; i < 21; ++i) k[i] = X_WWrist * k_Wrist[i];
    return k;
  }
};

FrameRenderer::FrameRenderer(std::shared_ptr<const twin::RobotModel> model, const render::EglContext& context,
                             const twin::TaskScene* scene, FrameRenderOptions options)
    : options_(std::move(options)) {
  impl_ = std::make_unique<Impl>(model, context, options_);
  Impl& I = *impl_;
  const twin::RobotModel& m = *I.model;
  // Cameras by name, in the order asked.
  std::string valid;
  for (const auto& c : m.cameras) valid += (valid.empty() ? "" : ", ") + c.name;
  if (options_.cameras.empty())
    for (const auto& c : m.cameras) options_.cameras.push_back(c.name);
  for (const auto& name : options_.cameras) {
    int found = -1;
    for (std::size_t i = 0; i < m.cameras.size(); ++i)
      if (m.cameras[i].name == name) found = static_cast<int>(i);
    if (found < 0) throw std::invalid_argument("no camera '" + name + "' on " + m.name + "; its cameras: " + valid);
    I.camera_index.push_back(found);
    cameras_.push_back(&m.cameras[found]);
  }
  I.head_frame = m.findFrame("head");
  if (options_.human && options_.human_video) {
    const HumanVideo& v = *options_.human_video;
    if (!I.video.open(v.path, cv::CAP_FFMPEG)) throw std::runtime_error(v.path + ": cannot read this video");
    if (v.fps <= 0) throw std::invalid_argument(v.path + ": the video's frame rate must be positive");
  }

  twin::forwardKinematics(m, m.neutralConfiguration(), I.achieved);
  I.scene = render::robotScene(m, I.achieved);
  I.robot_items = I.scene.items.size();
  if (scene)
    for (const auto& object : scene->objects) {
      const std::uint16_t segment = I.scene.addSegment(object.name);
      for (const auto& part : object.parts) {
        render::SceneItem item;
        item.name = object.name;
        item.shape = shapeOf(part.kind);
        item.mesh = part.mesh;
        item.size = part.kind == twin::GeometryKind::kMesh ? Eigen::Vector3d::Ones() : part.size;
        item.X_WI = object.X_WO * part.X_LG;
        item.color = part.color;
        item.segment = segment;
        I.scene.add(std::move(item));
      }
    }
  for (int s = 0; s < 2; ++s) {
    try {
      I.robot_hand[s].emplace(m, kSides[s]);
      const auto tips = retarget::fingertipOptions(m, kSides[s]);
      I.palm[s] = m.linkIndex(tips.palm_link);
      I.R_PalmWrist[s] = retarget::FingertipRetargeter(I.model, tips).R_PalmWrist();
    } catch (const std::invalid_argument&) {
      // A robot without that hand: no robot skeleton, the human hand only from keypoints.
    }
    if (!options_.human) continue;
    const std::uint16_t segment = I.scene.addSegment(std::string("human_") + twin::toString(kSides[s]) + "_hand");
    // As many items as a whole hand has shapes (the standard hand, flat).
    const auto shapes = twin::handShapes(twin::skeletonFromKeypoints(
        twin::humanHandKeypoints(I.human_model, twin::HandAngles{}, kSides[s])));
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      render::SceneItem item;
      item.name = "human hand";
      item.shape = render::Shape::kSphere;
      item.size = Eigen::Vector3d::Constant(0.01);
      item.color = kSkin;
      item.segment = segment;
      item.visible = false;
      I.human_items[s].push_back(I.scene.add(std::move(item)));
    }
  }
}

FrameRenderer::~FrameRenderer() = default;

std::optional<HumanVideo> humanVideoOf(const TeleopLog& log) {
  const auto& extra = log.meta.extra;
  const auto video = extra.find("video"), intrinsic = extra.find("camera_intrinsic");
  if (video == extra.end() || intrinsic == extra.end() || !fs::exists(video->second)) return std::nullopt;
  HumanVideo v;
  v.path = video->second;
  try {
    const auto K = nlohmann::json::parse(intrinsic->second);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v.K(r, c) = K.at(r).at(c).get<double>();
    if (const auto rate = extra.find("rate_hz"); rate != extra.end()) v.fps = std::stod(rate->second);
  } catch (const std::exception& e) {
    throw std::invalid_argument(log.file + ": camera_intrinsic or rate_hz in its metadata unreadable (" + e.what() + ")");
  }
  return v;
}

void FrameRenderer::render(const ReplayFrame& frame, const TimelineFrame& input, RenderedViews& out) {
  Impl& I = *impl_;
  const twin::RobotModel& m = *I.model;
  twin::forwardKinematics(m, frame.q_achieved, I.achieved);
  twin::forwardKinematics(m, frame.q_target, I.target);
  render::updateRobotPoses(I.scene, I.achieved);

  std::vector<twin::HandSkeleton> robot_hands, human_hands;
  for (int s = 0; s < 2; ++s)
    if (I.robot_hand[s]) robot_hands.push_back((*I.robot_hand[s])(I.achieved));

  out.robot.resize(cameras_.size());
  out.human.clear();
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    const Eigen::Isometry3d X_WC = render::cameraPose(m, I.achieved, I.camera_index[c]);
    render::setCameraHousingVisible(I.scene, m, I.camera_index[c], false);
    out.robot[c] = I.renderer.render(I.scene, *cameras_[c], X_WC, options_.passes);
    render::setCameraHousingVisible(I.scene, m, I.camera_index[c], true);
    if (options_.skeleton && !out.robot[c].color.data.empty()) {
      cv::Mat rgb = rgbView(out.robot[c].color);
      render::drawStrokes(rgb, render::skeletonStrokes(*cameras_[c], X_WC, robot_hands, options_.overlay),
                          options_.overlay);
    }
  }
  if (!options_.human) return;

  // The human embodiment: the same scene without the robot, the hands as capsules.
  for (std::size_t i = 0; i < I.robot_items; ++i) I.scene.items[i].visible = false;
  for (int s = 0; s < 2; ++s) {
    const auto keypoints = I.humanKeypoints(input, s);
    const auto& items = I.human_items[s];
    if (!keypoints) {
      for (std::size_t i : items) I.scene.items[i].visible = false;
      continue;
    }
    const twin::HandSkeleton skeleton = twin::skeletonFromKeypoints(*keypoints);
    human_hands.push_back(skeleton);
    const auto shapes = twin::handShapes(skeleton);
    for (std::size_t k = 0; k < items.size(); ++k) {
      render::SceneItem& item = I.scene.items[items[k]];
      if (k >= shapes.size()) {
        item.visible = false;
        continue;
      }
      const twin::HandShape& sh = shapes[k];
      item.visible = true;
      if (sh.kind == twin::HandShape::Kind::kSphere) {
        item.shape = render::Shape::kSphere;
        item.size = Eigen::Vector3d::Constant(sh.radius);
        item.X_WI = Eigen::Isometry3d::Identity();
        item.X_WI.translation() = sh.a;
      } else {
        item.shape = render::Shape::kCylinder;
        item.size = Eigen::Vector3d(sh.radius, sh.radius, (sh.b - sh.a).norm());
        item.X_WI = between(sh.a, sh.b);
      }
    }
  }
  render::RenderPasses color_only;
  color_only.depth = color_only.segmentation = false;
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    const Eigen::Isometry3d X_WC = render::cameraPose(m, I.achieved, I.camera_index[c]);
    const auto& video = options_.human_video;
    render::RenderedFrame f;
    // The demonstration's own video where it has one for this camera, else
    // (and past the video's end) the human hand model.
    if (!(video && video->camera == cameras_[c]->name && I.videoView(*video, *cameras_[c], frame.t, f.color)))
      f = I.renderer.render(I.scene, *cameras_[c], X_WC, color_only);
    if (options_.skeleton) {
      cv::Mat rgb = rgbView(f.color);
      render::drawStrokes(rgb, render::skeletonStrokes(*cameras_[c], X_WC, human_hands, options_.overlay),
                          options_.overlay);
    }
    out.human.push_back(std::move(f.color));
  }
  for (std::size_t i = 0; i < I.robot_items; ++i) I.scene.items[i].visible = true;
  for (const auto& items : I.human_items)
    for (std::size_t i : items) I.scene.items[i].visible = false;
}

namespace {

std::string numbered(const std::string& prefix, std::size_t frame) {
  std::ostringstream s;
  s << prefix << "_" << std::setw(6) << std::setfill('0') << frame << ".png";
  return s.str();
}

// Writes through a temporary beside `path` that keeps its extension (OpenCV
// picks the image or file format by it), renamed when whole.
template <typename Write>
void atomically(const fs::path& path, Write&& write) {
  twin::AtomicFile file(path.string(), twin::AtomicFile::TemporaryName::kKeepExtension);
  write(file.temporaryPath());
  file.commit();
}

}  // namespace

nlohmann::json runRenderJob(std::shared_ptr<const twin::RobotModel> model, Replay& replay, const Timeline& timeline,
                            const twin::TaskScene* scene, const render::EglContext& context,
                            const RenderJobOptions& options, const std::string& out_dir,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  if (options.every < 1) throw std::invalid_argument("render: --every must be at least 1");
  if (&replay.model() != model.get()) throw std::invalid_argument("render: the replay runs another model");
  FrameRenderOptions frame_options = options.frame;
  if (frame_options.human && !frame_options.human_video) frame_options.human_video = humanVideoOf(timeline.log());
  FrameRenderer frames(model, context, scene, frame_options);
  const fs::path out(out_dir);
  fs::create_directories(out);
  const auto& cameras = frames.cameras();
  const double fps = timeline.rate() / options.every;
  const std::size_t total = (timeline.frameCount() + options.every - 1) / options.every;

  std::vector<std::unique_ptr<Mp4Writer>> robot_video, human_video;
  const VideoCodec codec = options.video ? findVideoCodec(options.video_codec) : VideoCodec{};
  for (const auto* c : cameras) {
    if (options.video) {
      robot_video.push_back(std::make_unique<Mp4Writer>((out / (c->name + ".mp4")).string(), fps, codec));
      if (options.frame.human)
        human_video.push_back(
            std::make_unique<Mp4Writer>((out / ("human_" + c->name + ".mp4")).string(), fps, codec));
    }
  }
  nlohmann::json files = nlohmann::json::array();
  RenderedViews views;
  TimelineFrame input;
  std::size_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  replay.run(timeline, [&](const ReplayFrame& f) {
    if (options.on_replayed) options.on_replayed(f);
    if (f.index % static_cast<std::size_t>(options.every) != 0) return;
    timeline.frame(f.index, input);
    frames.render(f, input, views);
    if (options.on_rendered) options.on_rendered(f, cameras, views);
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      const std::string& name = cameras[c]->name;
      const render::RenderedFrame& r = views.robot[c];
      if (options.images) {
        if (!r.color.data.empty())
          atomically(out / numbered(name, f.index), [&](const std::string& p) { render::writePng(p, r.color); });
        if (!r.depth.data.empty())
          atomically(out / numbered(name + "_depth", f.index),
                     [&](const std::string& p) { render::writeDepthPng(p, r.depth); });
        if (!r.segmentation.data.empty())
          atomically(out / numbered(name + "_seg", f.index),
                     [&](const std::string& p) { render::writeSegmentationPng(p, r.segmentation); });
        if (c < views.human.size())
          atomically(out / numbered("human_" + name, f.index),
                     [&](const std::string& p) { render::writePng(p, views.human[c]); });
      }
      if (options.video) {
        if (!r.color.data.empty()) robot_video[c]->add(r.color);
        if (c < views.human.size()) human_video[c]->add(views.human[c]);
      }
    }
    ++done;
    if (progress) progress(done, total);
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json summary;
  summary["frames"] = done;
  summary["every"] = options.every;
  summary["fps"] = fps;
  summary["renderer"] = context.renderer();
  summary["platform"] = context.platform();
  summary["seconds"] = seconds;
  summary["frames_per_s"] = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
  summary["scene"] = scene ? scene->name : "";
  summary["human"] = options.frame.human;
  summary["human_video"] = frame_options.human_video ? frame_options.human_video->path : "";
  summary["skeleton"] = options.frame.skeleton;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const twin::CameraDesc& cam = *cameras[c];
    const auto convention =
        cam.model == twin::CameraModel::kFisheye ? render::DepthConvention::kRay : render::DepthConvention::kOpticalAxis;
    atomically(out / (cam.name + ".yaml"),
               [&](const std::string& p) { render::writeCameraFile(p, cam, convention); });
    nlohmann::json j;
    j["name"] = cam.name;
    j["model"] = twin::toString(cam.model);
    j["width"] = cam.width;
    j["height"] = cam.height;
    j["depth"] = render::toString(convention);
    j["camera_file"] = cam.name + ".yaml";
    if (options.video) {
      j["video"] = cam.name + ".mp4";
      j["codec"] = robot_video[c]->finish();
      if (options.frame.human) {
        j["human_video"] = "human_" + cam.name + ".mp4";
        human_video[c]->finish();
      }
    }
    summary["cameras"].push_back(j);
  }
  twin::writeFileAtomically((out / "summary.json").string(), summary.dump(2) + "\n");
  return summary;
}

}  // namespace egotwin::replay
