// The GL renderer on whatever EGL gives (Mesa llvmpipe in CI): markers at
// known 3-D points land where OpenCV's projectPoints / fisheye::projectPoints
// put them (0.5 px, over the whole image), depth equals the metric distance
// (1 mm at 1 m; along the axis for the pinhole, along the ray for the
// fisheye), segment ids name the items hit. Skipped where EGL is unavailable.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <random>

#include "render/camera_projection.h"
#include "tests/support/egl_support.h"
#include "tests/support/test_support.h"

namespace egotwin::render {
namespace {


twin::CameraDesc egoCamera() {
  twin::CameraDesc c;
  c.name = "ego";
  c.model = twin::CameraModel::kPinhole;
  c.width = 1280;
  c.height = 720;
  c.fx = c.fy = 700;
  c.cx = 640;
  c.cy = 360;
  return c;
}

twin::CameraDesc distortedPinhole() {
  twin::CameraDesc c;
  c.name = "distorted";
  c.model = twin::CameraModel::kPinhole;
  c.width = 640;
  c.height = 480;
  c.fx = 420;
  c.fy = 425;
  c.cx = 317.3;
  c.cy = 243.6;
  c.distortion = {-0.15, 0.04, 0.0012, -0.0007, 0.0};
  return c;
}

twin::CameraDesc wristFisheye(std::vector<double> k = {0, 0, 0, 0}) {
  twin::CameraDesc c;
  c.name = "right_wrist";
  c.model = twin::CameraModel::kFisheye;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 190;
  c.cx = 320;
  c.cy = 240;
  c.distortion = std::move(k);
  c.fov_deg = 160;
  return c;
}

cv::Mat K(const twin::CameraDesc& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}

std::vector<cv::Point2d> opencvProject(const twin::CameraDesc& c, const std::vector<cv::Point3d>& p) {
  std::vector<cv::Point2d> uv;
  std::vector<double> d = c.distortion;
  if (c.model == twin::CameraModel::kFisheye) {
    d.resize(4, 0.0);
    cv::fisheye::projectPoints(p, uv, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(c), d);
  } else {
    d.resize(5, 0.0);
    cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(c), d, uv);
  }
  return uv;
}

// A pose whose z axis is `axis`.
Eigen::Isometry3d facing(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  X.translation() = centre;
  return X;
}

// An arbitrary camera pose, so that the world-to-camera path is exercised.
Eigen::Isometry3d someCameraPose() {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  X_WC.translation() = Eigen::Vector3d(0.4, -1.2, 0.9);
  return X_WC;
}

// Flat white discs (7 px in radius) facing the camera at points p_C, each
// its own segment; checks their rendered centroids against OpenCV's pixels.
void checkMarkers(const twin::CameraDesc& camera, const std::vector<cv::Point3d>& points_all) {
  const auto reference_all = opencvProject(camera, points_all);
  std::vector<cv::Point3d> points;
  std::vector<cv::Point2d> reference;
  const double margin = 14;
  for (std::size_t i = 0; i < points_all.size(); ++i)
    if (reference_all[i].x > margin && reference_all[i].x < camera.width - 1 - margin &&
        reference_all[i].y > margin && reference_all[i].y < camera.height - 1 - margin) {
      points.push_back(points_all[i]);
      reference.push_back(reference_all[i]);
    }
  ASSERT_GT(points.size(), 20u);
  const Eigen::Isometry3d X_WC = someCameraPose();
  Scene scene;
  const double f = std::max(camera.fx, camera.fy);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p(points[i].x, points[i].y, points[i].z);
    const bool fisheye = camera.model == twin::CameraModel::kFisheye;
    const Eigen::Vector3d axis = fisheye ? p.normalized() : Eigen::Vector3d::UnitZ();
    const double r = 7 * (fisheye ? p.norm() : p.z()) / f;
    SceneItem disc;
    disc.name = "marker " + std::to_string(i);
    disc.shape = Shape::kCylinder;
    disc.size = {r, r, 1e-4};
    disc.color = twin::Rgba{1, 1, 1, 1};
    disc.segment = scene.addSegment(disc.name);
    disc.X_WI = X_WC * facing(p, axis);
    scene.add(disc);
  }
  Renderer renderer(test::sharedEglContext());
  const RenderedFrame frame = renderer.render(scene, camera, X_WC);
  const int W = camera.width;
  double worst = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint16_t id = scene.items[i].segment;
    // The marker's pixels by id, then the intensity-weighted centroid of
    // the colour in a window around them (bilinear edges count in part).
    int u0 = W, u1 = -1, v0 = camera.height, v1 = -1;
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < W; ++u)
        if (frame.segmentation.data[v * W + u] == id) {
          u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
        }
    ASSERT_GE(u1, 0) << "marker " << i << " not seen; expected at " << reference[i];
    double sum = 0, su = 0, sv = 0;
    for (int v = std::max(0, v0 - 3); v <= std::min(camera.height - 1, v1 + 3); ++v)
      for (int u = std::max(0, u0 - 3); u <= std::min(W - 1, u1 + 3); ++u) {
        const double w = frame.color.data[3 * (v * W + u) + 1];
        sum += w, su += w * u, sv += w * v;
      }
    const Eigen::Vector2d centroid(su / sum, sv / sum);
    const double error = (centroid - Eigen::Vector2d(reference[i].x, reference[i].y)).norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, 0.5) << camera.name << " marker " << i << " at " << reference[i] << ": centroid "
                          << centroid.transpose();
    // The id at the expected pixel is the marker's.
    EXPECT_EQ(frame.segmentation.data[std::lround(reference[i].y) * W + std::lround(reference[i].x)], id);
  }
  std::cout << camera.name << ": " << points.size() << " markers, worst centroid error " << worst << " px\n";
}

TEST(Renderer, PinholeMarkersLandWhereOpenCvProjects) {
  EGOTWIN_REQUIRE_EGL();
  const auto camera = egoCamera();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> depth(0.5, 3.0), jitter(-10, 10);
  std::vector<cv::Point3d> points;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 9; ++i) {
      const double u = 20 + i * (camera.width - 40) / 8.0 + jitter(rng);
      const double v = 20 + j * (camera.height - 40) / 5.0 + jitter(rng);
      const double z = depth(rng);
      points.emplace_back((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
    }
  checkMarkers(camera, points);
}

TEST(Renderer, DistortedPinholeMarkersLandWhereOpenCvProjects) {
  EGOTWIN_REQUIRE_EGL();
  const auto camera = distortedPinhole();
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> depth(0.5, 3.0), jitter(-8, 8);
  std::vector<cv::Point3d> points;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 8; ++i) {
      const double u = 10 + i * (camera.width - 20) / 7.0 + jitter(rng);
      const double v = 10 + j * (camera.height - 20) / 5.0 + jitter(rng);
      const double z = depth(rng);
      points.emplace_back((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
    }
  checkMarkers(camera, points);
}

std::vector<cv::Point3d> fisheyePoints(int seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> distance(0.4, 2.5), jitter(-0.02, 0.02);
  std::vector<cv::Point3d> points;
  points.emplace_back(0, 0, 1);
  for (int ring = 1; ring <= 8; ++ring) {
    // Out to 76 degrees: the discs (2 degrees in radius) stay inside the 80.
    const double theta = ring * 9.5 * M_PI / 180;
    const int n = 4 + 3 * ring;
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * M_PI * (k + 0.5 * ring) / n + jitter(rng);
      const double d = distance(rng);
      points.emplace_back(d * std::sin(theta) * std::cos(phi), d * std::sin(theta) * std::sin(phi),
                          d * std::cos(theta));
    }
  }
  return points;
}

TEST(Renderer, FisheyeMarkersLandWhereOpenCvProjects) {
  EGOTWIN_REQUIRE_EGL();
  checkMarkers(wristFisheye(), fisheyePoints(21));
  auto distorted = wristFisheye({0.03, -0.008, 0.002, -0.0003});
  distorted.name = "distorted_fisheye";
  checkMarkers(distorted, fisheyePoints(22));
}

// A large flat box whose face toward the camera passes through p0 with
// normal n (pointing at the camera), in the camera frame.
SceneItem wall(const Eigen::Vector3d& p0, const Eigen::Vector3d& n, const Eigen::Isometry3d& X_WC) {
  SceneItem item;
  item.name = "wall";
  item.shape = Shape::kBox;
  item.size = {12, 12, 0.02};
  item.segment = 1;
  item.color = twin::Rgba{0.8f, 0.7f, 0.6f, 1};
  item.X_WI = X_WC * facing(p0 - n.normalized() * 0.01, n);
  return item;
}

TEST(Renderer, PinholeDepthIsAlongTheOpticalAxis) {
  EGOTWIN_REQUIRE_EGL();
  const auto camera = egoCamera();
  const Eigen::Isometry3d X_WC = someCameraPose();
  const Eigen::Vector3d p0(0.05, -0.03, 1.0), n = Eigen::Vector3d(0.3, -0.2, -1).normalized();
  Scene scene;
  scene.addSegment("wall");
  scene.add(wall(p0, n, X_WC));
  Renderer renderer(test::sharedEglContext());
  const auto frame = renderer.render(scene, camera, X_WC);
  EXPECT_EQ(frame.depth.convention, DepthConvention::kOpticalAxis);
  double worst = 0;
  int checked = 0;
  for (int v = 0; v < camera.height; v += 3)
    for (int u = 0; u < camera.width; u += 3) {
      // The pixel's ray (x, y, 1) meets the plane n . p = n . p0 at z:
      const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1);
      const double z = n.dot(p0) / n.dot(ray);
      if (z < 0.8 || z > 1.25) continue;
      const double error = std::abs(frame.depth.data[v * camera.width + u] - z);
      worst = std::max(worst, error);
      ++checked;
      ASSERT_LT(error, 1e-3) << "pixel " << u << ", " << v << ": depth "
                             << frame.depth.data[v * camera.width + u] << ", expected " << z;
      ASSERT_EQ(frame.segmentation.data[v * camera.width + u], 1);
    }
  EXPECT_GT(checked, 20000);
  std::cout << "pinhole depth: " << checked << " pixels, worst " << worst * 1000 << " mm\n";
}

TEST(Renderer, FisheyeDepthIsAlongTheRay) {
  EGOTWIN_REQUIRE_EGL();
  const auto camera = wristFisheye({0.03, -0.008, 0.002, -0.0003});
  const Eigen::Isometry3d X_WC = someCameraPose();
  Renderer renderer(test::sharedEglContext());
  // A wall straight ahead and one 65 degrees to the side (on a side face).
  for (double side : {0.0, 65.0}) {
    const double a = side * M_PI / 180;
    const Eigen::Vector3d dir(std::sin(a), 0, std::cos(a));
    const Eigen::Vector3d p0 = dir, n = -dir;
    Scene scene;
    scene.addSegment("wall");
    scene.add(wall(p0, n, X_WC));
    const auto frame = renderer.render(scene, camera, X_WC);
    EXPECT_EQ(frame.depth.convention, DepthConvention::kRay);
    EXPECT_EQ(renderer.stats().views, 5u) << "a 160-degree lens needs five cube faces, never the back one";
    // Rays by OpenCV's fisheye::undistortPoints (inside 70 degrees).
    std::vector<cv::Point2d> pixels, normalised;
    for (int v = 0; v < camera.height; v += 2)
      for (int u = 0; u < camera.width; u += 2) {
        const double r = std::hypot((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
        if (r < 70 * M_PI / 180) pixels.emplace_back(u, v);
      }
    cv::fisheye::undistortPoints(pixels, normalised, K(camera), camera.distortion);
    double worst = 0;
    int checked = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const Eigen::Vector3d ray(normalised[i].x, normalised[i].y, 1);
      const double distance = n.dot(p0) / n.dot(ray) * ray.norm();
      if (distance < 0.8 || distance > 1.25) continue;
      const int idx = static_cast<int>(pixels[i].y) * camera.width + static_cast<int>(pixels[i].x);
      const double error = std::abs(frame.depth.data[idx] - distance);
      worst = std::max(worst, error);
      ++checked;
      ASSERT_LT(error, 1e-3) << "wall at " << side << " deg, pixel " << pixels[i] << ": depth "
                             << frame.depth.data[idx] << ", expected " << distance;
    }
    EXPECT_GT(checked, 3000);
    std::cout << "fisheye depth, wall at " << side << " deg: " << checked << " pixels, worst "
              << worst * 1000 << " mm\n";
    // Outside the field of view (the image corners): black, no depth, no id.
    EXPECT_EQ(frame.depth.data[0], 0.0f);
    EXPECT_EQ(frame.segmentation.data[0], 0);
    EXPECT_EQ(frame.color.data[0] + frame.color.data[1] + frame.color.data[2], 0);
  }
}

TEST(Renderer, SegmentIdsNameTheItemsHit) {
  EGOTWIN_REQUIRE_EGL();
  const auto camera = egoCamera();
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  Scene scene;
  const Eigen::Vector3d centres[3] = {{-0.4, 0, 1.5}, {0, 0.1, 1.0}, {0.5, -0.1, 2.0}};
  const Shape shapes[3] = {Shape::kSphere, Shape::kBox, Shape::kCapsule};
  for (int i = 0; i < 3; ++i) {
    SceneItem item;
    item.name = toString(shapes[i]);
    item.shape = shapes[i];
    item.size = shapes[i] == Shape::kSphere ? Eigen::Vector3d(0.08, 0.08, 0.08) : Eigen::Vector3d(0.08, 0.08, 0.12);
    item.segment = scene.addSegment(item.name);
    item.X_WI.translation() = centres[i];
    scene.add(item);
  }
  // A wall behind them, and one hidden behind the wall.
  scene.addSegment("wall");
  scene.add(wall({0, 0, 3}, {0, 0, -1}, X_WC));
  scene.items.back().segment = 4;
  SceneItem hidden = scene.items[0];
  hidden.segment = scene.addSegment("hidden");
  hidden.X_WI.translation() = Eigen::Vector3d(0, 0, 4);
  scene.add(hidden);
  Renderer renderer(test::sharedEglContext());
  const auto frame = renderer.render(scene, camera, X_WC);
  for (int i = 0; i < 3; ++i) {
    const auto uv = project(camera, centres[i]);
    const int idx = std::lround(uv->y()) * camera.width + std::lround(uv->x());
    EXPECT_EQ(frame.segmentation.data[idx], i + 1) << scene.segment_names[i + 1];
  }
  // Depth through the centres: the box's front face is flat at z - 0.06;
  // the sphere (radius 0.08) is met at |c| - r along the ray through its
  // centre (its tessellation stands up to 1.5 mm inside).
  auto depthAt = [&](const Eigen::Vector3d& p) {
    const auto uv = project(camera, p);
    return frame.depth.data[std::lround(uv->y()) * camera.width + std::lround(uv->x())];
  };
  EXPECT_NEAR(depthAt(centres[1]), centres[1].z() - 0.06, 1e-3);
  const Eigen::Vector3d c0 = centres[0];
  EXPECT_NEAR(depthAt(c0), (c0.norm() - 0.08) * c0.z() / c0.norm(), 2e-3);
  EXPECT_EQ(frame.segmentation.data[0], 4);  // the wall in the corner
  EXPECT_EQ(std::count(frame.segmentation.data.begin(), frame.segmentation.data.end(), 5), 0);
}

TEST(Renderer, RobotSceneUploadsEachMeshOnce) {
  EGOTWIN_REQUIRE_EGL();
  const auto model = test::preset("r1pro_tesollo");
  twin::KinematicsData data(*model);
  forwardKinematics(*model, model->neutralConfiguration(), data);
  Scene scene = robotScene(*model, data);
  Renderer renderer(test::sharedEglContext());
  const int ego = 0;
  ASSERT_EQ(model->cameras[ego].name, "ego");
  // At neutral the arms hang out of the ego camera's view; the wrist
  // cameras see their hands.
  std::size_t robot_pixels = 0;
  for (int c = 0; c < static_cast<int>(model->cameras.size()); ++c)
    for (auto id : renderer.render(scene, model->cameras[c], cameraPose(*model, data, c)).segmentation.data)
      robot_pixels += c != ego && id > 0;
  const std::size_t uploaded = renderer.stats().meshes_uploaded;
  std::mt19937 rng(5);
  forwardKinematics(*model, test::randomConfiguration(*model, rng, 0.2), data);
  updateRobotPoses(scene, data);
  for (int c = 0; c < static_cast<int>(model->cameras.size()); ++c)
    renderer.render(scene, model->cameras[c], cameraPose(*model, data, c));
  EXPECT_EQ(renderer.stats().meshes_uploaded, uploaded);
  EXPECT_GT(robot_pixels, 1000u);
}

}  // namespace
}  // namespace egotwin::render
