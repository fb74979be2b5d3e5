// The Ego-Pi paper's finger skeleton overlay: one colour per finger, the
// same on human and robot hands, drawn finger by finger in depth order
// (the farthest first) so nearer fingers cover farther ones.
//
// Ports: in  hand skeletons in the world (twin/hand_skeleton.h), a camera
//            (twin::CameraDesc) and its pose X_WC (optical frame);
//        out FingerStrokes (pixels, GL-free, in drawing order), drawn into
//            an 8-bit RGB image.
// Called by `egotwin render` and the dataset export, after the renderer.
//
// Bones are sampled along their 3-D segments and each sample projected
// through the camera's own model, so under the fisheye a bone curves as
// the lens bends it; where a bone leaves the field of view the line breaks.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

#include "twin/hand_skeleton.h"
#include "twin/robot_description.h"

namespace cv {
class Mat;
}

namespace egotwin::render {

using Rgb8 = std::array<std::uint8_t, 3>;

// Thumb red, index yellow, middle green, ring blue, little magenta.
inline constexpr std::array<Rgb8, twin::kSkeletonFingers> kFingerColors = {
    {{230, 40, 40}, {245, 205, 30}, {40, 190, 70}, {40, 110, 240}, {205, 60, 215}}};

struct FingerStroke {
  int hand = 0;      // index into the skeletons given
  int finger = 0;    // 0 thumb .. 4 little
  double depth = 0;  // m: the mean distance of the finger's joints from the camera
  // The wrist-to-tip line as pieces the camera sees (px), and the joints it sees.
  std::vector<std::vector<Eigen::Vector2d>> polylines;
  std::vector<Eigen::Vector2d> joints;
};

struct OverlayStyle {
  double line_px = 3;   // line width at 1280 px image width, scaled with the image
  double joint_px = 3;  // joint dot radius, likewise
  int samples_per_bone = 12;  // points per bone where the camera bends lines (fisheye, distortion)
};

// Every finger of every hand, farthest first. A finger with no joint in
// front of the camera is left out.
std::vector<FingerStroke> skeletonStrokes(const twin::CameraDesc& camera, const Eigen::Isometry3d& X_WC,
                                          const std::vector<twin::HandSkeleton>& hands_W,
                                          const OverlayStyle& style = {});

// Draws the strokes in order onto an 8-bit, 3-channel RGB image
// (anti-aliased lines, filled joint dots in a darker shade of the finger's colour).
void drawStrokes(cv::Mat& rgb, const std::vector<FingerStroke>& strokes, const OverlayStyle& style = {});

}  // namespace egotwin::render
