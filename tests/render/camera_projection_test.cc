#include "render/camera_projection.h"

#include <gtest/gtest.h>

namespace egotwin::render {
namespace {

twin::CameraDesc pinhole() {
  twin::CameraDesc c;
  c.model = twin::CameraModel::kPinhole;
  c.width = 1280;
  c.height = 720;
  c.fx = c.fy = 700;
  c.cx = 640;
  c.cy = 360;
  c.distortion = {0, 0, 0, 0, 0};
  return c;
}

twin::CameraDesc fisheye() {
  twin::CameraDesc c;
  c.model = twin::CameraModel::kFisheye;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 190;
  c.cx = 320;
  c.cy = 240;
  c.distortion = {0, 0, 0, 0};
  c.fov_deg = 160;
  return c;
}

TEST(CameraProjection, PinholeByHand) {
  const auto uv = project(pinhole(), {0.1, -0.05, 1.0});
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 640 + 70, 1e-9);
  EXPECT_NEAR(uv->y(), 360 - 35, 1e-9);
  EXPECT_FALSE(project(pinhole(), {0, 0, -1}));
}

TEST(CameraProjection, PinholeRadialDistortionByHand) {
  auto c = pinhole();
  c.distortion = {0.1, 0, 0, 0, 0};
  const auto uv = project(c, {0.2, 0, 1.0});  // r^2 = 0.04: factor 1.004
  EXPECT_NEAR(uv->x(), 640 + 700 * 0.2 * 1.004, 1e-9);
}

TEST(CameraProjection, EquidistantFisheyeByHand) {
  // 60 degrees off-axis: r = f theta = 190 * pi / 3.
  const double t = M_PI / 3;
  const auto uv = project(fisheye(), {std::sin(t), 0, std::cos(t)});
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 320 + 190 * t, 1e-9);
  EXPECT_NEAR(uv->y(), 240, 1e-9);
  // Beyond the 160-degree field of view: 85 degrees off-axis.
  const double out = 85 * M_PI / 180;
  EXPECT_FALSE(project(fisheye(), {0, std::sin(out), std::cos(out)}));
  EXPECT_TRUE(project(fisheye(), {0, 0, 1}));
}

}  // namespace
}  // namespace egotwin::render
