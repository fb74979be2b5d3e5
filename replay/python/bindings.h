// What the binding files of egotwin._core share: the robot handle, NumPy
// arrays that own C++ buffers (no copy on the way out), and input checks.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <memory>
#include <string>
#include <vector>

#include "twin/hand_side.h"
#include "twin/robot_model.h"

namespace egotwin::python {

namespace nb = nanobind;

// A loaded robot; every other object of the package holds one.
struct Robot {
  std::shared_ptr<const twin::RobotModel> model;
};
// Loads one as egotwin.Robot's constructor does (bind_model.cc).
Robot loadRobot(const std::string& robot, const std::string& urdf, const std::vector<std::string>& model_path,
                const std::string& model_source, bool allow_missing_meshes);

// Read-only C-contiguous float64 input of any shape (the Python layer
// converts with numpy.ascontiguousarray first).
using DoubleIn = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;

// A NumPy array that takes over `data` (moved to the heap and freed with
// the array).
template <typename T>
nb::ndarray<nb::numpy, T> toNumpy(std::vector<T>&& data, std::vector<std::size_t> shape) {
  auto* owned = new std::vector<T>(std::move(data));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(owned->data(), shape.size(), shape.data(), owner);
}

// Rows of an (N, width) or (width,) input; throws ValueError naming `what`.
std::size_t rowsOf(const DoubleIn& a, std::size_t width, const char* what);
twin::HandSide parseSide(const std::string& side);
// One configuration of shape (nq,); throws ValueError naming `what`. The
// second form gives `fallback` for an empty array (the argument left out).
Eigen::VectorXd configurationOf(const twin::RobotModel& m, const DoubleIn& q, const char* what);
Eigen::VectorXd configurationOr(const twin::RobotModel& m, const DoubleIn& q, const Eigen::VectorXd& fallback,
                                const char* what);
// An (N, 4, 4) row-major stack of poses.
void putPose(const Eigen::Isometry3d& X, double* out);
Eigen::Isometry3d poseFrom(const double* rowmajor16);

void bindModel(nb::module_& m);
void bindRetarget(nb::module_& m);
void bindCollision(nb::module_& m);
void bindCommands(nb::module_& m);

}  // namespace egotwin::python
