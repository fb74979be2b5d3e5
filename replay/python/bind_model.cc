// egotwin._core.Robot: loading, forward kinematics, Jacobians, the URDF.
#include <nanobind/stl/map.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "replay/pipeline/robot_loading.h"
#include "replay/python/bindings.h"
#include "twin/kinematics.h"
#include "twin/urdf_writer.h"

namespace egotwin::python {
namespace {

}  // namespace

Robot loadRobot(const std::string& robot, const std::string& urdf, const std::vector<std::string>& model_path,
           const std::string& model_source, bool allow_missing_meshes) {
  if (robot.empty() == urdf.empty()) throw nb::value_error("give one of robot (a preset or config file) and urdf");
  replay::RobotRequest request;
  request.robot = robot;
  request.urdf = urdf;
  request.model_path = model_path;
  request.allow_missing_meshes = allow_missing_meshes;
  if (model_source == "embedded") request.model_source = twin::ModelSource::kEmbedded;
  else if (model_source == "vendor") request.model_source = twin::ModelSource::kVendor;
  else if (!model_source.empty())
    throw nb::value_error(("model_source: expected 'embedded' or 'vendor', got '" + model_source + "'").c_str());
  nb::gil_scoped_release release;
  return Robot{replay::loadRobot(request)};
}

namespace {

nb::ndarray<nb::numpy, double> vector(const Eigen::VectorXd& v) {
  return toNumpy(std::vector<double>(v.data(), v.data() + v.size()), {static_cast<std::size_t>(v.size())});
}

// Poses of every link (frames = false) or named frame, (N, count, 4, 4).
nb::ndarray<nb::numpy, double> poses(const Robot& r, const DoubleIn& q, bool frames) {
  const twin::RobotModel& m = *r.model;
  const std::size_t n = rowsOf(q, m.nq, "q");
  const std::size_t count = frames ? m.frame_name.size() : m.link_name.size();
  std::vector<double> out(n * count * 16);
  {
    nb::gil_scoped_release release;
    twin::KinematicsData data(m);
    for (std::size_t i = 0; i < n; ++i) {
      twin::forwardKinematics(m, Eigen::Map<const Eigen::VectorXd>(q.data() + i * m.nq, m.nq), data);
      const auto& X = frames ? data.X_WF : data.X_WL;
      for (std::size_t k = 0; k < count; ++k) putPose(X[k], out.data() + (i * count + k) * 16);
    }
  }
  return toNumpy(std::move(out), {n, count, 4, 4});
}

nb::ndarray<nb::numpy, double> jacobian(const Robot& r, const DoubleIn& q, const std::string& name, bool frame,
                                        const std::vector<double>& point) {
  const twin::RobotModel& m = *r.model;
  const Eigen::VectorXd qv = configurationOf(m, q, "q");
  if (point.size() != 3) throw nb::value_error("point: expected 3 values (m, in the link frame)");
  twin::KinematicsData data(m);
  twin::forwardKinematics(m, qv, data);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  if (frame) twin::frameJacobian(m, data, m.frameIndex(name), J);
  else twin::linkJacobian(m, data, m.linkIndex(name), Eigen::Vector3d(point[0], point[1], point[2]), J);
  std::vector<double> out(6 * m.nq);
  for (int row = 0; row < 6; ++row)
    for (int c = 0; c < m.nq; ++c) out[row * m.nq + c] = J(row, c);
  return toNumpy(std::move(out), {6, static_cast<std::size_t>(m.nq)});
}

}  // namespace

void bindModel(nb::module_& m) {
  nb::class_<Robot>(m, "Robot",
                    "A compiled robot model (immutable): the R1 Pro with its mounted hands from a preset or config, "
                    "or a bare URDF. W is the root link's frame; lengths in m, angles in rad.")
      .def(
          "__init__",
          [](Robot* self, const std::string& robot, const std::string& urdf, const std::vector<std::string>& path,
             const std::string& source, bool allow_missing) {
            new (self) Robot(loadRobot(robot, urdf, path, source, allow_missing));
          },
          nb::arg("robot") = "", nb::arg("urdf") = "",
           nb::arg("model_path") = std::vector<std::string>{}, nb::arg("model_source") = "",
           nb::arg("allow_missing_meshes") = false,
           "Loads a preset name (r1pro_tesollo, r1pro_inspire) or robot config file, or a bare URDF. model_source: "
           "'embedded' or 'vendor' (overrides the config); model_path: folders searched for package:// files.")
      .def_prop_ro("name", [](const Robot& r) { return r.model->name; })
      .def_prop_ro("nq", [](const Robot& r) { return r.model->nq; }, "number of coordinates")
      .def_prop_ro("link_names", [](const Robot& r) { return r.model->link_name; }, "links, parents first")
      .def_prop_ro("joint_names", [](const Robot& r) { return r.model->joint_name; }, "joints, fixed ones included")
      .def_prop_ro("frame_names", [](const Robot& r) { return r.model->frame_name; }, "named frames (cameras, head)")
      .def_prop_ro(
          "camera_names",
          [](const Robot& r) {
            std::vector<std::string> names;
            for (const auto& c : r.model->cameras) names.push_back(c.name);
            return names;
          },
          "cameras the robot config declares")
      .def_prop_ro(
          "coordinate_names",
          [](const Robot& r) {
            std::vector<std::string> names;
            for (int j : r.model->q_joint) names.push_back(r.model->joint_name[j]);
            return names;
          },
          "the joint of each coordinate, in q order")
      .def_prop_ro("q_lower", [](const Robot& r) { return vector(r.model->q_lower); }, nb::rv_policy::move,
                   "lower limits (nq), rad or m")
      .def_prop_ro("q_upper", [](const Robot& r) { return vector(r.model->q_upper); }, nb::rv_policy::move,
                   "upper limits (nq), rad or m")
      .def_prop_ro(
          "mimic_leader",
          [](const Robot& r) { return r.model->q_mimic_leader; },
          "per coordinate, the coordinate it follows (-1: none)")
      .def_prop_ro("groups", [](const Robot& r) { return r.model->groups; }, "group name -> coordinates")
      .def("neutral", [](const Robot& r) { return vector(r.model->neutralConfiguration()); },
           "zero, moved inside the limits, mimic applied (nq)")
      .def(
          "apply_mimic",
          [](const Robot& r, const DoubleIn& q) {
            Eigen::VectorXd v = configurationOf(*r.model, q, "q");
            r.model->applyMimic(v);
            return vector(v);
          },
          nb::arg("q"), "q with every mimic follower set from its leader")
      .def("link_poses", [](const Robot& r, const DoubleIn& q) { return poses(r, q, false); }, nb::arg("q"),
           "X_WL of every link, (N, links, 4, 4), for q of shape (N, nq) (mimic followers as given)")
      .def("frame_poses", [](const Robot& r, const DoubleIn& q) { return poses(r, q, true); }, nb::arg("q"),
           "X_WF of every named frame, (N, frames, 4, 4), for q of shape (N, nq)")
      .def(
          "link_jacobian",
          [](const Robot& r, const DoubleIn& q, const std::string& link, const std::vector<double>& point) {
            return jacobian(r, q, link, false, point);
          },
          nb::arg("q"), nb::arg("link"), nb::arg("point") = std::vector<double>{0, 0, 0},
          "(6, nq) geometric Jacobian of a point fixed to `link` (p_LP, m), in W's axes: rows 0-2 its linear "
          "velocity, rows 3-5 the link's angular velocity")
      .def(
          "frame_jacobian",
          [](const Robot& r, const DoubleIn& q, const std::string& frame) {
            return jacobian(r, q, frame, true, {0, 0, 0});
          },
          nb::arg("q"), nb::arg("frame"), "(6, nq) geometric Jacobian of a named frame's origin, in W's axes")
      .def("urdf", [](const Robot& r) { return twin::writeUrdf(*r.model); },
           "the compiled model as one URDF (mounted hands included; meshes by absolute path)")
      .def("__repr__", [](const Robot& r) {
        return "<egotwin.Robot " + r.model->name + ": " + std::to_string(r.model->link_name.size()) + " links, nq=" +
               std::to_string(r.model->nq) + ">";
      });
}

}  // namespace egotwin::python
