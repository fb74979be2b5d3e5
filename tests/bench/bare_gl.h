// The floor under a renderer's frame rate on this GL: a model's visual
// triangles, posed once, drawn with one flat shader into an FBO and read
// back, nothing else (no LOD, lights, segmentation, overlays or per-link
// draws). egotwin-bench render's ratio_vs_bare_gl is ours over this.
#pragma once

#include <Eigen/Geometry>

#include "render/egl_context.h"
#include "twin/robot_description.h"
#include "twin/robot_model.h"

namespace egotwin::bench {

struct BareGlFigures {
  double fps = 0;
  std::size_t triangles = 0;
};

// The model at its neutral configuration seen from a pinhole camera at
// X_WC (optical axes), `frames` frames, each drawn and its colour read back.
BareGlFigures bareGl(const render::EglContext& context, const twin::RobotModel& model,
                     const twin::CameraDesc& camera, const Eigen::Isometry3d& X_WC, int frames);

}  // namespace egotwin::bench
