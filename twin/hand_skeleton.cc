#include "twin/hand_skeleton.h"

#include <Eigen/Geometry>

namespace egotwin::twin {

HandSkeleton skeletonFromKeypoints(const HandKeypoints& keypoints) {
  HandSkeleton s;
  s.wrist = keypoints[0];
  for (int f = 0; f < kSkeletonFingers; ++f)
    for (int k = 0; k < 4; ++k) s.fingers[f].push_back(keypoints[1 + 4 * f + k]);
  return s;
}

HandSkeleton transformed(const HandSkeleton& skeleton, const Eigen::Isometry3d& X) {
  HandSkeleton s;
  s.wrist = X * skeleton.wrist;
  for (int f = 0; f < kSkeletonFingers; ++f)
    for (const auto& p : skeleton.fingers[f]) s.fingers[f].push_back(X * p);
  return s;
}

std::vector<HandShape> handShapes(const HandSkeleton& skeleton, double radius) {
  // Relative girth per finger (thumb .. little) and taper per bone outward:
  // round figures for an adult hand (index proximal phalanx ~18 mm across).
  constexpr double kFingerScale[kSkeletonFingers] = {1.15, 1.0, 1.0, 0.95, 0.85};
  constexpr double kTaper = 0.12;
  std::vector<HandShape> shapes;
  auto sphere = [&](const Eigen::Vector3d& c, double r, int finger) {
    shapes.push_back({HandShape::Kind::kSphere, c, c, r, finger});
  };
  auto bone = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, int finger) {
    if ((b - a).norm() > 1e-6) shapes.push_back({HandShape::Kind::kCylinder, a, b, r, finger});
  };
  const double palm = 1.1 * radius;
  sphere(skeleton.wrist, palm, -1);
  for (int f = 0; f < kSkeletonFingers; ++f) {
    const auto& pts = skeleton.fingers[f];
    if (pts.empty()) continue;
    bone(skeleton.wrist, pts[0], palm, -1);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double r = radius * kFingerScale[f] * (1 - kTaper * static_cast<double>(k));
      sphere(pts[k], r, f);
      if (k + 1 < pts.size()) bone(pts[k], pts[k + 1], r, f);
    }
  }
  // Between the four fingers' bases: the palm's breadth.
  for (int f = 1; f + 1 < kSkeletonFingers; ++f)
    if (!skeleton.fingers[f].empty() && !skeleton.fingers[f + 1].empty())
      bone(skeleton.fingers[f][0], skeleton.fingers[f + 1][0], palm, -1);
  return shapes;
}

}  // namespace egotwin::twin
