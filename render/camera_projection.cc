#include "render/camera_projection.h"

#include <cmath>

namespace egotwin::render {

namespace {

double coefficient(const twin::CameraDesc& c, std::size_t i) {
  return i < c.distortion.size() ? c.distortion[i] : 0.0;
}

}  // namespace

std::optional<Eigen::Vector2d> project(const twin::CameraDesc& c, const Eigen::Vector3d& p) {
  if (c.model == twin::CameraModel::kPinhole) {
    if (p.z() <= 0) return std::nullopt;
    const double x = p.x() / p.z(), y = p.y() / p.z();
    const double k1 = coefficient(c, 0), k2 = coefficient(c, 1), p1 = coefficient(c, 2),
                 p2 = coefficient(c, 3), k3 = coefficient(c, 4);
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    return Eigen::Vector2d(c.fx * xd + c.cx, c.fy * yd + c.cy);
  }
  // theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
  // OpenCV's cv::fisheye model (../shared/FACTS.md).
  const double r = std::hypot(p.x(), p.y());
  const double theta = std::atan2(r, p.z());
  if (c.fov_deg > 0 && theta > c.fov_deg * M_PI / 360.0) return std::nullopt;
  const double t2 = theta * theta;
  const double theta_d =
      theta * (1 + t2 * (coefficient(c, 0) + t2 * (coefficient(c, 1) +
                                                    t2 * (coefficient(c, 2) + t2 * coefficient(c, 3)))));
  const double scale = r > 1e-12 ? theta_d / r : 1.0 / std::max(p.z(), 1e-12);
  return Eigen::Vector2d(c.fx * p.x() * scale + c.cx, c.fy * p.y() * scale + c.cy);
}

}  // namespace egotwin::render
