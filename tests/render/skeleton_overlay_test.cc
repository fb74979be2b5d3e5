#include "render/skeleton_overlay.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "render/camera_projection.h"
#include "retarget/fingertip_retarget.h"
#include "retarget/hand_skeleton.h"
#include "tests/support/test_support.h"
#include "twin/hand_skeleton.h"

namespace egotwin::render {
namespace {

twin::CameraDesc pinhole() {
  twin::CameraDesc c;
  c.model = twin::CameraModel::kPinhole;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 400;
  c.cx = 320;
  c.cy = 240;
  return c;
}

twin::CameraDesc fisheye() {
  twin::CameraDesc c = pinhole();
  c.model = twin::CameraModel::kFisheye;
  c.fx = c.fy = 190;
  c.distortion = {0, 0, 0, 0};
  c.fov_deg = 160;
  return c;
}

// A hand in the camera's optical frame (the camera at the world origin,
// looking along +z): the wrist at depth `z`, each finger a straight line
// across the image at its own depth.
twin::HandSkeleton fanHand(const std::array<double, 5>& finger_depth) {
  twin::HandSkeleton s;
  s.wrist = {0, 0.10, 0.5};
  for (int f = 0; f < 5; ++f) {
    const double x = -0.08 + 0.04 * f;
    for (int k = 1; k <= 4; ++k) s.fingers[f].push_back({x, 0.10 - 0.04 * k, finger_depth[f]});
  }
  return s;
}

TEST(SkeletonOverlay, FingersAreDrawnFarthestFirst) {
  const std::array<double, 5> depth = {0.45, 0.62, 0.38, 0.55, 0.50};
  const twin::HandSkeleton hand = fanHand(depth);
  const auto strokes = skeletonStrokes(pinhole(), Eigen::Isometry3d::Identity(), {hand});
  ASSERT_EQ(strokes.size(), 5u);
  std::vector<int> order;
  for (const auto& s : strokes) order.push_back(s.finger);
  EXPECT_EQ(order, (std::vector<int>{1, 3, 4, 0, 2}));
  for (std::size_t i = 1; i < strokes.size(); ++i) EXPECT_GE(strokes[i - 1].depth, strokes[i].depth);
  // The depth is the mean distance of the finger's joints from the camera centre.
  const auto& far = strokes.front();
  double mean = 0;
  for (const auto& p : hand.fingers[1]) mean += p.norm() / 4;
  EXPECT_NEAR(far.depth, mean, 1e-12);
}

TEST(SkeletonOverlay, TwoHandsInterleaveByDepth) {
  twin::HandSkeleton near = fanHand({0.4, 0.4, 0.4, 0.4, 0.4}), far = fanHand({0.8, 0.8, 0.8, 0.3, 0.8});
  const auto strokes = skeletonStrokes(pinhole(), Eigen::Isometry3d::Identity(), {near, far});
  ASSERT_EQ(strokes.size(), 10u);
  EXPECT_EQ(strokes.front().hand, 1);
  // The far hand's ring finger (0.3 m) is nearer than every finger of the near hand.
  EXPECT_EQ(strokes.back().hand, 1);
  EXPECT_EQ(strokes.back().finger, 3);
}

TEST(SkeletonOverlay, NearerFingersCoverFartherOnesWhereTheyCross) {
  // Two fingers crossing in the image: index far, middle near.
  twin::HandSkeleton s;
  s.wrist = {0, 0.2, 1.0};
  s.fingers[1] = {{-0.2, -0.2, 1.2}, {0.2, 0.2, 1.2}};   // a diagonal, far
  s.fingers[2] = {{0.2, -0.2, 0.6}, {-0.2, 0.2, 0.6}};   // the other diagonal, near
  for (bool swap : {false, true}) {
    twin::HandSkeleton h = s;
    if (swap) {  // the same lines, depths exchanged
      for (auto& p : h.fingers[1]) p *= 0.5;
      for (auto& p : h.fingers[2]) p *= 2.0;
    }
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
    const auto strokes = skeletonStrokes(pinhole(), Eigen::Isometry3d::Identity(), {h});
    drawStrokes(image, strokes);
    // Both lines pass through the image centre (their midpoints lie on the optical axis).
    const cv::Vec3b c = image.at<cv::Vec3b>(240, 320);
    const Rgb8 expected = kFingerColors[swap ? 1 : 2];
    EXPECT_EQ(c[0], expected[0]) << "swap " << swap;
    EXPECT_EQ(c[1], expected[1]) << "swap " << swap;
    EXPECT_EQ(c[2], expected[2]) << "swap " << swap;
  }
}

TEST(SkeletonOverlay, BonesBendThroughTheFisheyeAndStayStraightThroughAPinhole) {
  // One long bone across the field of view, 30 cm in front.
  twin::HandSkeleton s;
  s.wrist = {-0.4, 0.15, 0.3};
  s.fingers[0] = {{0.4, 0.15, 0.3}};
  OverlayStyle style;
  style.samples_per_bone = 16;
  for (const auto& camera : {fisheye(), pinhole()}) {
    const auto strokes = skeletonStrokes(camera, Eigen::Isometry3d::Identity(), {s}, style);
    ASSERT_EQ(strokes.size(), 1u);
    double worst_off_model = 0, bulge = 0;
    for (const auto& line : strokes[0].polylines) {
      for (const auto& uv : line) {
        // Every sample is the camera model's own projection of a point on the bone.
        const auto ray = unproject(camera, uv);
        ASSERT_TRUE(ray);
        // The point on the bone's line (y = 0.15, z = 0.3) along that ray.
        const Eigen::Vector3d d = *ray;
        const double t = 0.3 / d.z();
        worst_off_model = std::max(worst_off_model, std::abs(d.y() * t - 0.15));
        const Eigen::Vector2d a = line.front(), b = line.back(), ab = (b - a).normalized();
        const Eigen::Vector2d rel = uv - a;
        bulge = std::max(bulge, std::abs(rel.x() * ab.y() - rel.y() * ab.x()));
      }
    }
    EXPECT_LT(worst_off_model, 1e-6);
    if (camera.model == twin::CameraModel::kFisheye) {
      EXPECT_GT(bulge, 20) << "a straight bone far off-axis curves under the fisheye";
      EXPECT_EQ(strokes[0].polylines.size(), 1u);
    } else {
      EXPECT_LT(bulge, 1e-6);
    }
  }
}

TEST(SkeletonOverlay, LinesBreakWhereTheyLeaveTheFisheyesFieldOfView) {
  twin::HandSkeleton s;
  s.wrist = {-0.3, 0, 0.2};
  // A joint in view, then a tip behind the lens plane: out of the 160-degree view.
  s.fingers[0] = {{0, 0, 0.25}, {0.3, 0, -0.2}};
  const auto strokes = skeletonStrokes(fisheye(), Eigen::Isometry3d::Identity(), {s});
  ASSERT_EQ(strokes.size(), 1u);
  ASSERT_EQ(strokes[0].polylines.size(), 1u);
  // The whole first bone and part of the second: more than one bone's samples, fewer than two.
  EXPECT_GT(strokes[0].polylines[0].size(), 13u);
  EXPECT_LT(strokes[0].polylines[0].size(), 25u);
  EXPECT_EQ(strokes[0].joints.size(), 1u) << "the tip lies outside the field of view";
  // A finger with nothing in front of the camera is left out.
  s.fingers[0] = {{0.3, 0, -0.2}};
  EXPECT_TRUE(skeletonStrokes(fisheye(), Eigen::Isometry3d::Identity(), {s}).empty());
}

TEST(SkeletonOverlay, CameraPoseIsHonoured) {
  // The same hand seen from a camera moved 1 m back along its axis: same order, depths + 1 m on axis.
  const twin::HandSkeleton hand = fanHand({0.45, 0.62, 0.38, 0.55, 0.50});
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Eigen::Vector3d(0, 0, -1);
  const auto moved = skeletonStrokes(pinhole(), X_WC, {hand});
  const auto here = skeletonStrokes(pinhole(), Eigen::Isometry3d::Identity(), {hand});
  ASSERT_EQ(moved.size(), here.size());
  for (std::size_t i = 0; i < moved.size(); ++i) EXPECT_EQ(moved[i].finger, here[i].finger);
  const Eigen::Vector2d tip_here = here[0].joints.back(), tip_moved = moved[0].joints.back();
  EXPECT_LT((tip_moved - Eigen::Vector2d(320, 240)).norm(), (tip_here - Eigen::Vector2d(320, 240)).norm());
}

TEST(HandSkeleton, FromKeypointsFollowsHaMeROrder) {
  twin::HandKeypoints k;
  for (int i = 0; i < 21; ++i) k[i] = Eigen::Vector3d(i, 0, 0);
  const auto s = twin::skeletonFromKeypoints(k);
  EXPECT_EQ(s.wrist.x(), 0);
  for (int f = 0; f < 5; ++f) {
    ASSERT_EQ(s.fingers[f].size(), 4u);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(s.fingers[f][j].x(), 1 + 4 * f + j);
  }
  // Capsules: a sphere on every keypoint, and a bone between consecutive ones.
  const auto shapes = twin::handShapes(s);
  int spheres = 0, bones = 0;
  for (const auto& sh : shapes) (sh.kind == twin::HandShape::Kind::kSphere ? spheres : bones)++;
  EXPECT_EQ(spheres, 21);
  EXPECT_EQ(bones, 5 + 5 * 3 + 3);
}

TEST(RobotHandSkeleton, TipsAreTheTipLinksAndFingersRunFromThePalm) {
  for (const char* preset : {"r1pro_tesollo", "r1pro_inspire"}) {
    const auto model = test::preset(preset);
    std::mt19937 rng(3);
    twin::KinematicsData data(*model);
    const Eigen::VectorXd q = test::randomConfiguration(*model, rng, 0.05);
    twin::forwardKinematics(*model, q, data);
    for (auto side : {twin::HandSide::kLeft, twin::HandSide::kRight}) {
      const retarget::RobotHandSkeleton skeleton(*model, side);
      const twin::HandSkeleton s = skeleton(data);
      const auto tips = retarget::fingertipOptions(*model, side);
      EXPECT_TRUE(s.wrist.isApprox(data.X_WL[model->linkIndex(tips.palm_link)].translation()));
      for (int f = 0; f < 5; ++f) {
        ASSERT_GE(s.fingers[f].size(), 2u) << preset;
        EXPECT_LE(s.fingers[f].size(), 5u) << preset;
        EXPECT_TRUE(s.fingers[f].back().isApprox(data.X_WL[model->linkIndex(tips.tip_links[f])].translation()))
            << preset << " finger " << f;
        // Consecutive joints are apart (coincident joint origins count once).
        for (std::size_t k = 1; k < s.fingers[f].size(); ++k)
          EXPECT_GT((s.fingers[f][k] - s.fingers[f][k - 1]).norm(), 3e-3) << preset << " finger " << f;
      }
      // DG-5F fingers have four joints each, at distinct origins, then the tip.
      if (std::string(preset) == "r1pro_tesollo") {
        for (int f = 0; f < 5; ++f) EXPECT_EQ(s.fingers[f].size(), 5u) << "finger " << f;
      }
    }
  }
}

}  // namespace
}  // namespace egotwin::render
