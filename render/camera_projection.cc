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

std::optional<Eigen::Vector3d> unproject(const twin::CameraDesc& c, const Eigen::Vector2d& uv) {
  const double xd = (uv.x() - c.cx) / c.fx, yd = (uv.y() - c.cy) / c.fy;
  if (c.model == twin::CameraModel::kPinhole) {
    const double k1 = coefficient(c, 0), k2 = coefficient(c, 1), p1 = coefficient(c, 2),
                 p2 = coefficient(c, 3), k3 = coefficient(c, 4);
    // Newton on distort(x, y) = (xd, yd), from the distorted point; the
    // Jacobian is the distortion's own, in closed form.
    double x = xd, y = yd;
    bool converged = k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0;
    for (int it = 0; it < 50 && !converged; ++it) {
      const double r2 = x * x + y * y;
      const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
      const double dradial = k1 + r2 * (2 * k2 + 3 * k3 * r2);  // d radial / d r2
      const double fx_ = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) - xd;
      const double fy_ = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y - yd;
      if (std::hypot(fx_, fy_) < 1e-12) {
        converged = true;
        break;
      }
      const double a = radial + 2 * x * x * dradial + 2 * p1 * y + 6 * p2 * x;
      const double b = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
      const double d = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
      const double e = radial + 2 * y * y * dradial + 6 * p1 * y + 2 * p2 * x;
      const double det = a * e - b * d;
      if (std::abs(det) < 1e-15) break;
      x -= (e * fx_ - b * fy_) / det;
      y -= (a * fy_ - d * fx_) / det;
    }
    if (!converged || !std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
    return Eigen::Vector3d(x, y, 1).normalized();
  }
  const double theta_d = std::hypot(xd, yd);
  if (theta_d < 1e-15) return Eigen::Vector3d(0, 0, 1);
  const double k1 = coefficient(c, 0), k2 = coefficient(c, 1), k3 = coefficient(c, 2),
               k4 = coefficient(c, 3);
  // Newton on theta (1 + k1 theta^2 + ...) = theta_d; the polynomial must
  // rise on the way (a lens cannot fold back on itself).
  double theta = theta_d;
  bool converged = false;
  for (int it = 0; it < 50; ++it) {
    const double t2 = theta * theta;
    const double f = theta * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)))) - theta_d;
    if (std::abs(f) < 1e-12) {
      converged = true;
      break;
    }
    const double df = 1 + t2 * (3 * k1 + t2 * (5 * k2 + t2 * (7 * k3 + t2 * 9 * k4)));
    if (df <= 0) break;
    theta -= f / df;
    if (!(theta >= 0 && theta < M_PI)) break;
  }
  if (!converged) return std::nullopt;
  if (c.fov_deg > 0 && theta > c.fov_deg * M_PI / 360.0) return std::nullopt;
  const double s = std::sin(theta) / theta_d;
  return Eigen::Vector3d(xd * s, yd * s, std::cos(theta));
}

}  // namespace egotwin::render
