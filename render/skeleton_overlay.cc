#include "render/skeleton_overlay.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/camera_projection.h"

namespace egotwin::render {

namespace {

// Whether straight lines stay straight in the image.
bool bendsLines(const twin::CameraDesc& c) {
  if (c.model == twin::CameraModel::kFisheye) return true;
  return std::any_of(c.distortion.begin(), c.distortion.end(), [](double k) { return k != 0; });
}

}  // namespace

std::vector<FingerStroke> skeletonStrokes(const twin::CameraDesc& camera, const Eigen::Isometry3d& X_WC,
                                          const std::vector<twin::HandSkeleton>& hands_W,
                                          const OverlayStyle& style) {
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const int samples = bendsLines(camera) ? std::max(1, style.samples_per_bone) : 1;
  std::vector<FingerStroke> strokes;
  for (std::size_t h = 0; h < hands_W.size(); ++h) {
    const twin::HandSkeleton& hand = hands_W[h];
    for (int f = 0; f < twin::kSkeletonFingers; ++f) {
      const auto& joints = hand.fingers[f];
      if (joints.empty()) continue;
      FingerStroke s;
      s.hand = static_cast<int>(h);
      s.finger = f;
      // The wrist, then the finger's joints, in the camera frame.
      std::vector<Eigen::Vector3d> chain{X_CW * hand.wrist};
      for (const auto& p : joints) chain.push_back(X_CW * p);
      bool in_front = false;
      for (std::size_t k = 1; k < chain.size(); ++k) {
        s.depth += chain[k].norm();
        in_front |= chain[k].z() > 0;
      }
      s.depth /= static_cast<double>(chain.size() - 1);
      if (!in_front) continue;
      std::vector<Eigen::Vector2d> piece;
      auto flush = [&] {
        if (piece.size() >= 2) s.polylines.push_back(piece);
        piece.clear();
      };
      for (std::size_t k = 0; k + 1 < chain.size(); ++k)
        for (int i = (k == 0 ? 0 : 1); i <= samples; ++i) {
          const Eigen::Vector3d p = chain[k] + (chain[k + 1] - chain[k]) * (static_cast<double>(i) / samples);
          if (const auto uv = project(camera, p)) piece.push_back(*uv);
          else flush();
        }
      flush();
      for (std::size_t k = 1; k < chain.size(); ++k)
        if (const auto uv = project(camera, chain[k])) s.joints.push_back(*uv);
      strokes.push_back(std::move(s));
    }
  }
  // Farthest first; ties keep hand and finger order, so the drawing is deterministic.
  std::stable_sort(strokes.begin(), strokes.end(),
                   [](const FingerStroke& a, const FingerStroke& b) { return a.depth > b.depth; });
  return strokes;
}

void drawStrokes(cv::Mat& rgb, const std::vector<FingerStroke>& strokes, const OverlayStyle& style) {
  if (rgb.type() != CV_8UC3) throw std::invalid_argument("drawStrokes: expected an 8-bit, 3-channel image");
  // cv::line takes fixed-point coordinates: 4 fractional bits keep sub-pixel placement.
  constexpr int kShift = 4;
  constexpr double kOne = 1 << kShift;
  const double scale = rgb.cols / 1280.0;
  const int width = std::max(1, static_cast<int>(std::lround(style.line_px * scale)));
  const int dot = std::max(1, static_cast<int>(std::lround(style.joint_px * scale)));
  auto fixed = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * kOne)), static_cast<int>(std::lround(p.y() * kOne)));
  };
  for (const FingerStroke& s : strokes) {
    const Rgb8& c = kFingerColors.at(static_cast<std::size_t>(s.finger));
    const cv::Scalar color(c[0], c[1], c[2]), dark(c[0] * 0.6, c[1] * 0.6, c[2] * 0.6);
    for (const auto& line : s.polylines) {
      std::vector<cv::Point> pts;
      for (const auto& p : line) pts.push_back(fixed(p));
      cv::polylines(rgb, pts, false, color, width, cv::LINE_AA, kShift);
    }
    for (const auto& j : s.joints) cv::circle(rgb, fixed(j), dot * static_cast<int>(kOne), dark, cv::FILLED, cv::LINE_AA, kShift);
  }
}

}  // namespace egotwin::render
