// egotwin._core: the C++ core's entry points for the Python package.
#include <stdexcept>

#include "replay/python/bindings.h"
#include "twin/errors.h"

namespace egotwin::python {

std::size_t rowsOf(const DoubleIn& a, std::size_t width, const char* what) {
  if (a.ndim() == 1 && a.shape(0) == width) return 1;
  if (a.ndim() == 2 && a.shape(1) == width) return a.shape(0);
  std::string got = "(";
  for (std::size_t i = 0; i < a.ndim(); ++i) got += (i ? ", " : "") + std::to_string(a.shape(i));
  throw nb::value_error((std::string(what) + ": expected shape (N, " + std::to_string(width) + ") or (" +
                         std::to_string(width) + ",), got " + got + (a.ndim() == 1 ? ",)" : ")"))
                            .c_str());
}

Eigen::VectorXd configurationOf(const twin::RobotModel& m, const DoubleIn& q, const char* what) {
  if (q.ndim() != 1 || q.shape(0) != static_cast<std::size_t>(m.nq))
    throw nb::value_error((std::string(what) + ": expected one configuration, shape (" + std::to_string(m.nq) + ",)").c_str());
  return Eigen::Map<const Eigen::VectorXd>(q.data(), m.nq);
}

Eigen::VectorXd configurationOr(const twin::RobotModel& m, const DoubleIn& q, const Eigen::VectorXd& fallback,
                                const char* what) {
  return q.size() == 0 ? fallback : configurationOf(m, q, what);
}

twin::HandSide parseSide(const std::string& side) {
  if (side == "left") return twin::HandSide::kLeft;
  if (side == "right") return twin::HandSide::kRight;
  throw nb::value_error(("side: expected 'left' or 'right', got '" + side + "'").c_str());
}

void putPose(const Eigen::Isometry3d& X, double* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = X.matrix()(r, c);
}

Eigen::Isometry3d poseFrom(const double* m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) X.matrix()(r, c) = m[4 * r + c];
  return X;
}

}  // namespace egotwin::python

NB_MODULE(_core, m) {
  m.doc() = "egotwin's C++ core: robot models, kinematics, hand maps, arm IK, the collision audit, and the "
            "replay, audit, render and export commands. Use it through the `egotwin` package.";
  // A bad file (URDF, config, hand map, log) names the file, line and field.
  nanobind::exception<egotwin::twin::ModelError>(m, "ModelError", PyExc_ValueError);
  egotwin::python::bindModel(m);
  egotwin::python::bindRetarget(m);
  egotwin::python::bindCollision(m);
  egotwin::python::bindCommands(m);
}
