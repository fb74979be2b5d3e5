// Golden images: the embedded models in three poses, seen from a fixed
// camera beside the robot, against PNGs committed in tests/render/golden/,
// compared with thresholds (llvmpipe builds may differ in the last bit of a
// shade or an edge pixel), not byte for byte. EGOTWIN_UPDATE_GOLDEN=1
// rewrites them (review the pictures before committing them) and skips the
// comparison, saying so. Skipped where EGL is unavailable.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "render/renderer.h"
#include "twin/hand_poses.h"
#include "tests/support/egl_support.h"
#include "tests/support/test_support.h"

namespace egotwin::render {
namespace {

namespace fs = std::filesystem;

fs::path goldenDir() { return fs::path(test::assetsDir()).parent_path() / "tests" / "render" / "golden"; }

twin::CameraDesc observer() {
  twin::CameraDesc c;
  c.name = "observer";
  c.model = twin::CameraModel::kPinhole;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = 260;
  c.cx = 160;
  c.cy = 120;
  return c;
}

// The optical frame at `eye` looking at `target`, image down along the world's -z.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d(0, 0, -1).cross(z).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

// Neutral; the arms forward at chest height; the hands closed (every hand
// joint at 70% of the way to its upper limit).
Eigen::VectorXd pose(const twin::RobotModel& m, int which) {
  Eigen::VectorXd q = m.neutralConfiguration();
  auto set = [&](const std::string& joint, double v) {
    const int i = m.qIndex(joint);
    q[i] = std::clamp(v, m.q_lower[i], m.q_upper[i]);
  };
  if (which >= 1)
    for (const char* side : {"left", "right"}) {
      const double s = std::string(side) == "left" ? 1 : -1;
      set(std::string(side) + "_arm_joint1", -0.9);
      set(std::string(side) + "_arm_joint2", 0.15 * s);
      set(std::string(side) + "_arm_joint4", -1.2);
    }
  if (which >= 2)
    for (const char* group : {"left_hand", "right_hand"})
      for (int c : m.groups.at(group)) q[c] = m.q_lower[c] + 0.7 * (m.q_upper[c] - m.q_lower[c]);
  m.applyMimic(q);
  return q;
}

struct Difference {
  double mean = 0;         // mean absolute difference per channel, 0-255
  double far_share = 0;    // share of pixels with a channel off by more than 48
};

Difference compare(const cv::Mat& a, const cv::Mat& b) {
  Difference d;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  d.mean = cv::mean(diff.reshape(1))[0];
  int far = 0;
  for (int r = 0; r < diff.rows; ++r)
    for (int c = 0; c < diff.cols; ++c) {
      const cv::Vec3b v = diff.at<cv::Vec3b>(r, c);
      far += std::max({v[0], v[1], v[2]}) > 48;
    }
  d.far_share = static_cast<double>(far) / (diff.rows * diff.cols);
  return d;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, EmbeddedModelInThreePosesMatchesItsPicture) {
  EGOTWIN_REQUIRE_EGL();
  const auto model = test::preset(GetParam());
  twin::KinematicsData data(*model);
  Renderer renderer(test::sharedEglContext());
  const bool update = std::getenv("EGOTWIN_UPDATE_GOLDEN") != nullptr;
  const Eigen::Isometry3d X_WC = lookAt({1.6, -0.9, 1.5}, {0.1, 0, 1.05});
  cv::Mat previous;
  for (int which = 0; which < 3; ++which) {
    twin::forwardKinematics(*model, pose(*model, which), data);
    const Scene scene = robotScene(*model, data);
    RenderPasses color_only;
    color_only.depth = color_only.segmentation = false;
    const cv::Mat image = toMat(renderer.render(scene, observer(), X_WC, color_only).color);
    const fs::path path = goldenDir() / (GetParam() + "_pose" + std::to_string(which) + ".png");
    if (update) {
      fs::create_directories(path.parent_path());
      ASSERT_TRUE(cv::imwrite(path.string(), image)) << path;
      continue;
    }
    const cv::Mat golden = cv::imread(path.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(golden.empty()) << "no golden image " << path << " (EGOTWIN_UPDATE_GOLDEN=1 writes it)";
    ASSERT_EQ(golden.size(), image.size());
    const Difference d = compare(image, golden);
    EXPECT_LT(d.mean, 1.0) << path;
    EXPECT_LT(d.far_share, 0.005) << path;
    // The robot fills a good part of the picture and the poses differ.
    cv::Mat gray;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::countNonZero(gray), image.total() / 10) << path;
    if (!previous.empty()) {
      EXPECT_GT(compare(image, previous).far_share, 0.003) << path << " looks like the last pose";
    }
    previous = image;
  }
  // Rewriting compares nothing: say so rather than pass.
  if (update) GTEST_SKIP() << "EGOTWIN_UPDATE_GOLDEN is set: rewrote the three golden images of " << GetParam()
                           << " in " << goldenDir() << " (compared nothing; review them before committing)";
}

// The link group a link's pixels count toward: "arm" (the arms' links),
// "hand" (everything mounted below an arm's last link), "" otherwise.
std::string linkGroup(const twin::RobotModel& m, int link) {
  if (m.link_name[link].find("_arm_") != std::string::npos) return "arm";
  for (int l = m.link_parent[link]; l >= 0; l = m.link_parent[l])
    if (m.link_name[l].find("arm_link7") != std::string::npos) return "hand";
  return "";
}

// Per group, the pixels a render shows of it.
std::map<std::string, std::vector<bool>> groupMasks(const twin::RobotModel& m, const Scene& scene,
                                                    const SegmentationImage& seg) {
  std::map<std::string, std::vector<bool>> out;
  for (const char* g : {"arm", "hand"}) out[g].assign(seg.data.size(), false);
  std::vector<std::string> group_of(scene.segment_names.size());
  for (std::size_t id = 1; id < scene.segment_names.size(); ++id) {
    const int l = m.findLink(scene.segment_names[id]);
    if (l >= 0) group_of[id] = linkGroup(m, l);
  }
  for (std::size_t i = 0; i < seg.data.size(); ++i) {
    const std::string& g = group_of.at(seg.data[i]);
    if (!g.empty()) out[g][i] = true;
  }
  return out;
}

// The embedded models' silhouettes against the vendor models', per link
// group (arms, hands), in the open, fist and pinch hand poses with the
// arms forward, from the observer and from beside the right hand.
TEST_P(Golden, EmbeddedSilhouettesMatchTheVendorModels) {
  EGOTWIN_REQUIRE_EGL();
  EGOTWIN_REQUIRE_VENDOR();
  const auto ours = test::preset(GetParam(), twin::ModelSource::kEmbedded);
  const auto theirs = test::preset(GetParam(), twin::ModelSource::kVendor);
  const std::string poses_file =
      test::assetsDir() + (GetParam() == "r1pro_tesollo" ? "/models/dg5f/poses.yaml" : "/models/inspire/poses.yaml");
  const auto poses = twin::loadHandPoses(poses_file);
  Renderer renderer(test::sharedEglContext());
  RenderPasses seg_only;
  seg_only.color = seg_only.depth = false;
  double worst = 1;
  for (const char* name : {"open", "fist", "pinch"}) {
    std::vector<std::map<std::string, std::vector<bool>>> masks[2];
    std::vector<Eigen::Isometry3d> views;
    for (int k = 0; k < 2; ++k) {
      const auto& m = k == 0 ? *ours : *theirs;
      Eigen::VectorXd q = pose(m, 1);
      twin::applyHandPose(m, twin::findHandPose(poses, name, poses_file), q);
      m.applyMimic(q);
      twin::KinematicsData data(m);
      twin::forwardKinematics(m, q, data);
      if (k == 0) {
        const Eigen::Vector3d wrist = data.X_WL[m.linkIndex("right_arm_link7")].translation();
        views = {lookAt({1.6, -0.9, 1.5}, {0.1, 0, 1.05}), lookAt(wrist + Eigen::Vector3d(0.3, -0.3, 0.2), wrist)};
      }
      const Scene scene = robotScene(m, data);
      for (const auto& X_WC : views)
        masks[k].push_back(groupMasks(m, scene, renderer.render(scene, observer(), X_WC, seg_only).segmentation));
    }
    for (std::size_t v = 0; v < views.size(); ++v)
      for (const char* g : {"arm", "hand"}) {
        const auto &a = masks[0][v].at(g), &b = masks[1][v].at(g);
        std::size_t both = 0, either = 0;
        for (std::size_t i = 0; i < a.size(); ++i) both += a[i] && b[i], either += a[i] || b[i];
        if (either < 200) continue;  // the group is (nearly) out of this view
        const double iou = double(both) / double(either);
        EXPECT_GE(iou, 0.9) << name << " view " << v << " " << g;
        RecordProperty(std::string(name) + "_view" + std::to_string(v) + "_" + g + "_iou", std::to_string(iou));
        worst = std::min(worst, iou);
      }
  }
  RecordProperty("worst_iou", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Presets, Golden, ::testing::Values("r1pro_tesollo", "r1pro_inspire"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace egotwin::render
