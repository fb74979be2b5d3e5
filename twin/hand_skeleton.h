// A hand as lines: the wrist and, per finger, its joints out to the tip.
// The one shape the skeleton overlay draws for human and robot hands alike,
// so a finger has the same colour on both (the Ego-Pi paper's overlay).
//
// Ports: in  21 hand keypoints (HaMeR order, twin/human_hand.h), or a
//            robot hand's link origins (retarget/hand_skeleton.h);
//        out HandSkeleton in whatever frame the points were given.
// Called by the renderer's overlay and the human hand's capsules.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <vector>

#include "twin/human_hand.h"

namespace egotwin::twin {

inline constexpr int kSkeletonFingers = 5;  // thumb, index, middle, ring, little

struct HandSkeleton {
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();
  // Per finger, its joints from the one nearest the palm to the tip (a
  // robot finger may have fewer than a human's four).
  std::array<std::vector<Eigen::Vector3d>, kSkeletonFingers> fingers;
};

// Keypoint k of finger f is keypoints[1 + 4 f + k] (HaMeR / OpenPose order).
HandSkeleton skeletonFromKeypoints(const HandKeypoints& keypoints);

// The skeleton moved by a rigid transform.
HandSkeleton transformed(const HandSkeleton& skeleton, const Eigen::Isometry3d& X);

// The human hand as shapes a renderer can draw: a sphere at every joint and
// a cylinder along every bone (capsules), radius tapering from the palm to
// the fingertips, in the frame of the keypoints. The palm is filled by
// cylinders from the wrist to each finger's base and between neighbouring
// bases. `radius` is the index finger's proximal radius (m).
struct HandShape {
  enum class Kind { kSphere, kCylinder };
  Kind kind = Kind::kSphere;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  // centre, or the axis's ends
  double radius = 0;  // m
  int finger = -1;    // 0-4, or -1 for the palm
};
std::vector<HandShape> handShapes(const HandSkeleton& skeleton, double radius = 0.009);

}  // namespace egotwin::twin
