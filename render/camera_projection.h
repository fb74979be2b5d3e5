// Camera models, GL-free: the pinhole with OpenCV's radial-tangential
// distortion and OpenCV's fisheye (Kannala-Brandt) model.
//
// Ports: in  a CameraDesc (from the robot config), points in the optical
//            camera frame (x right, y down, z forward, m);
//        out pixel coordinates (u right, v down, px), and back: the ray
//            through a pixel.
// Called by the renderer's remap and the skeleton overlay.
#pragma once

#include <Eigen/Core>

#include <optional>

#include "twin/robot_description.h"

namespace egotwin::render {

// Pixel of point p_C, or nothing when the model cannot see it (behind a
// pinhole camera, or outside the fisheye's field of view).
std::optional<Eigen::Vector2d> project(const twin::CameraDesc& camera, const Eigen::Vector3d& p_C);

// The inverse: the unit ray, in the optical frame, of the points that project
// to pixel `uv`, or nothing when no point does (outside the fisheye's field
// of view, or where the distortion polynomial cannot be inverted). Newton on
// the distortion, to 1e-12 in normalised coordinates.
std::optional<Eigen::Vector3d> unproject(const twin::CameraDesc& camera, const Eigen::Vector2d& uv);

}  // namespace egotwin::render
