// unproject() against OpenCV: cv::undistortPoints for the pinhole,
// cv::fisheye::undistortPoints and a round trip through
// cv::fisheye::projectPoints for the fisheye.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <random>

#include "render/camera_projection.h"

namespace egotwin::render {
namespace {

twin::CameraDesc camera(twin::CameraModel model, std::vector<double> distortion) {
  twin::CameraDesc c;
  c.model = model;
  c.width = 640;
  c.height = 480;
  const bool fisheye = model == twin::CameraModel::kFisheye;
  c.fx = fisheye ? 190 : 500;
  c.fy = fisheye ? 191 : 505;
  c.cx = 321.5;
  c.cy = 238.25;
  c.distortion = std::move(distortion);
  c.fov_deg = fisheye ? 160 : 0;
  return c;
}

cv::Mat K(const twin::CameraDesc& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}

TEST(CameraUnprojection, PinholeMatchesUndistortPoints) {
  const auto c = camera(twin::CameraModel::kPinhole, {-0.12, 0.03, 0.001, -0.0008, -0.002});
  std::vector<cv::Point2d> pixels, normalised;
  for (int v = 0; v < c.height; v += 24)
    for (int u = 0; u < c.width; u += 32) pixels.emplace_back(u + 0.3, v + 0.7);
  // Many iterations: OpenCV's default of 5 stops short near the corners.
  cv::undistortPoints(pixels, normalised, K(c), c.distortion, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const auto ray = unproject(c, {pixels[i].x, pixels[i].y});
    ASSERT_TRUE(ray) << pixels[i];
    EXPECT_NEAR(ray->x() / ray->z(), normalised[i].x, 1e-8) << pixels[i];
    EXPECT_NEAR(ray->y() / ray->z(), normalised[i].y, 1e-8) << pixels[i];
    // And back through project().
    const auto uv = project(c, *ray);
    ASSERT_TRUE(uv);
    EXPECT_NEAR(uv->x(), pixels[i].x, 1e-7);
    EXPECT_NEAR(uv->y(), pixels[i].y, 1e-7);
  }
}

TEST(CameraUnprojection, FisheyeMatchesOpenCv) {
  const std::vector<double> k = {0.04, -0.012, 0.003, -0.0004};
  const auto c = camera(twin::CameraModel::kFisheye, k);
  // Round trip: random rays inside 80 degrees, projected by OpenCV.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> theta(0, 80 * M_PI / 180), phi(-M_PI, M_PI);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < 400; ++i) {
    const double t = theta(rng), p = phi(rng);
    points.emplace_back(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
  }
  std::vector<cv::Point2d> pixels;
  cv::fisheye::projectPoints(points, pixels, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(c), k);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto ray = unproject(c, {pixels[i].x, pixels[i].y});
    ASSERT_TRUE(ray) << pixels[i];
    EXPECT_NEAR(ray->x(), points[i].x, 1e-9);
    EXPECT_NEAR(ray->y(), points[i].y, 1e-9);
    EXPECT_NEAR(ray->z(), points[i].z, 1e-9);
  }
  // Against cv::fisheye::undistortPoints (normalised x/z, y/z) inside 70
  // degrees, where its fixed 10 iterations have converged.
  std::vector<cv::Point2d> grid, normalised;
  for (int v = 0; v < c.height; v += 20)
    for (int u = 0; u < c.width; u += 20) {
      const auto ray = unproject(c, {u, v});
      if (ray && std::acos(ray->z()) < 70 * M_PI / 180) grid.emplace_back(u, v);
    }
  ASSERT_GT(grid.size(), 300u);
  cv::fisheye::undistortPoints(grid, normalised, K(c), k);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const auto ray = unproject(c, {grid[i].x, grid[i].y});
    EXPECT_NEAR(ray->x() / ray->z(), normalised[i].x, 1e-6) << grid[i];
    EXPECT_NEAR(ray->y() / ray->z(), normalised[i].y, 1e-6) << grid[i];
  }
  // Outside the 160 degrees: nothing (the image corners).
  EXPECT_FALSE(unproject(c, {0, 0}));
}

}  // namespace
}  // namespace egotwin::render
