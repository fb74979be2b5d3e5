// egotwin._core: hand maps, keypoints to angles, arm IK.
#include <nanobind/stl/array.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <random>

#include "replay/log/assets.h"
#include "replay/pipeline/teleop_step.h"
#include "replay/python/bindings.h"
#include "retarget/dg5f_angles.h"
#include "retarget/fingertip_retarget.h"
#include "retarget/hand_map.h"
#include "retarget/keypoint_angles.h"
#include "retarget/wrist_pose.h"
#include "twin/human_hand.h"

namespace egotwin::python {
namespace {

struct HandMap {
  Robot robot;
  std::shared_ptr<const retarget::HandMap> map;
};

HandMap makeHandMap(const std::string& name_or_path, const Robot& robot, const std::string& side) {
  const std::string maps = replay::findAssetsDir() + "/maps";
  const retarget::HandMapConfig config = retarget::loadHandMap(retarget::resolveHandMap(name_or_path, maps));
  return {robot, std::make_shared<retarget::HandMap>(config, robot.model, parseSide(side))};
}

// (N, 20) samples → q (N, nq) from `base` with the hand's targets and mimic
// followers written in, clamped (N, nq), unclamped (N, nq; NaN where the
// map writes nothing) and valid (N,). A refused sample keeps the last
// targets, as in a replay.
nb::tuple mapSamples(const HandMap& h, const DoubleIn& values, const DoubleIn& base) {
  const twin::RobotModel& m = *h.robot.model;
  const std::size_t n = rowsOf(values, 20, "values");
  const Eigen::VectorXd q0 = configurationOr(m, base, m.neutralConfiguration(), "base");
  const std::size_t nq = m.nq;
  std::vector<double> q(n * nq), unclamped(n * nq, std::nan(""));
  std::vector<std::uint8_t> clamped(n * nq, 0), valid(n, 0);
  {
    nb::gil_scoped_release release;
    retarget::HandTargets t = h.map->initialTargets();
    Eigen::VectorXd row = q0;
    for (std::size_t i = 0; i < n; ++i) {
      h.map->map(values.data() + 20 * i, 20, t);
      valid[i] = t.valid;
      row = q0;
      h.map->apply(t, row);
      std::copy(row.data(), row.data() + nq, q.data() + i * nq);
      for (int o = 0; o < h.map->outputs(); ++o) {
        const int c = h.map->coordinate(o);
        unclamped[i * nq + c] = t.unclamped[o];
        clamped[i * nq + c] = t.clamped[o];
      }
    }
  }
  return nb::make_tuple(toNumpy(std::move(q), {n, nq}), toNumpy(std::move(clamped), {n, nq}),
                        toNumpy(std::move(unclamped), {n, nq}), toNumpy(std::move(valid), {n}));
}

// (N, 21, 3) keypoints (m) → (N, 20) angles (rad) and ok (N,), by `convert`.
template <typename Convert>
nb::tuple perHand(const DoubleIn& keypoints, const std::string& side_name, Convert convert) {
  const twin::HandSide side = parseSide(side_name);
  const bool one = keypoints.ndim() == 2;
  if (!((keypoints.ndim() == 3 && keypoints.shape(1) == 21 && keypoints.shape(2) == 3) ||
        (one && keypoints.shape(0) == 21 && keypoints.shape(1) == 3)))
    throw nb::value_error("keypoints: expected shape (N, 21, 3) or (21, 3), m, HaMeR/MANO order");
  const std::size_t n = one ? 1 : keypoints.shape(0);
  std::vector<double> angles(n * 20, 0.0);
  std::vector<std::uint8_t> ok(n, 0);
  {
    nb::gil_scoped_release release;
    twin::HandKeypoints k;
    for (std::size_t i = 0; i < n; ++i) {
      for (int p = 0; p < 21; ++p) k[p] = Eigen::Map<const Eigen::Vector3d>(keypoints.data() + (i * 21 + p) * 3);
      ok[i] = convert(k, side, angles.data() + i * 20);
    }
  }
  return nb::make_tuple(toNumpy(std::move(angles), {n, 20}), toNumpy(std::move(ok), {n}));
}

// A side's arm IK as the replay builds it: the robot config's chain with
// its null-space term anchored at the calibration's posture.
struct ArmIk {
  Robot robot;
  std::shared_ptr<const replay::TeleopRig> rig;
  twin::HandSide side;
  const retarget::ArmIk& ik() const { return rig->arm(side); }
};

ArmIk makeArmIk(const Robot& robot, const std::string& side, const std::string& calibration) {
  const std::string path =
      calibration.empty() ? replay::findAssetsDir() + "/calibration/quest_r1pro.yaml" : calibration;
  return {robot, replay::makeTeleopRig(robot.model, {}, retarget::loadWristCalibration(path)), parseSide(side)};
}

// (N, 20) anatomical angles (rad) → (N, 21, 3) keypoints (m, wrist frame)
// of the standard human hand of that length.
nb::ndarray<nb::numpy, double> humanKeypoints(const DoubleIn& angles, const std::string& side_name, double length) {
  const twin::HandSide side = parseSide(side_name);
  const std::size_t n = rowsOf(angles, 20, "angles");
  std::vector<double> out(n * 21 * 3);
  {
    nb::gil_scoped_release release;
    const twin::HumanHandModel hand = twin::standardHumanHand(length);
    twin::HandAngles a;
    for (std::size_t i = 0; i < n; ++i) {
      std::copy(angles.data() + 20 * i, angles.data() + 20 * (i + 1), a.begin());
      const twin::HandKeypoints k = twin::humanHandKeypoints(hand, a, side);
      for (int p = 0; p < 21; ++p)
        for (int d = 0; d < 3; ++d) out[(i * 21 + p) * 3 + d] = k[p][d];
    }
  }
  return toNumpy(std::move(out), {n, 21, 3});
}

// The fingertip-vector retargeter on one hand, warm-started frame to frame
// as a stream: q (N, nq) from `base` with the hand written in, success (N,),
// residual (N,) m, iterations (N,).
struct Fingertips {
  Robot robot;
  std::shared_ptr<const retarget::FingertipRetargeter> retargeter;
};

nb::tuple retargetStream(const Fingertips& f, const DoubleIn& keypoints, const DoubleIn& base) {
  const twin::RobotModel& m = *f.robot.model;
  if (keypoints.ndim() != 3 || keypoints.shape(1) != 21 || keypoints.shape(2) != 3)
    throw nb::value_error("keypoints: expected shape (N, 21, 3), m, in the wrist frame");
  const Eigen::VectorXd q0 = configurationOr(m, base, m.neutralConfiguration(), "base");
  const std::size_t n = keypoints.shape(0), nq = m.nq;
  std::vector<double> q(n * nq), residual(n);
  std::vector<std::uint8_t> success(n);
  std::vector<std::int32_t> iterations(n);
  {
    nb::gil_scoped_release release;
    Eigen::VectorXd seed = f.retargeter->openConfiguration(), hand_q, row;
    twin::HandKeypoints k;
    for (std::size_t i = 0; i < n; ++i) {
      for (int p = 0; p < 21; ++p) k[p] = Eigen::Map<const Eigen::Vector3d>(keypoints.data() + (i * 21 + p) * 3);
      const retarget::FingertipResult r = f.retargeter->retarget(k, seed, hand_q);
      row = q0;
      f.retargeter->apply(hand_q, row);
      std::copy(row.data(), row.data() + nq, q.data() + i * nq);
      success[i] = r.success;
      residual[i] = r.residual;
      iterations[i] = r.iterations;
      seed = hand_q;
    }
  }
  return nb::make_tuple(toNumpy(std::move(q), {n, nq}), toNumpy(std::move(success), {n}),
                        toNumpy(std::move(residual), {n}), toNumpy(std::move(iterations), {n}));
}

}  // namespace

void bindRetarget(nb::module_& m) {
  m.def("_human_hand_keypoints", &humanKeypoints, nb::arg("angles"), nb::arg("side"), nb::arg("hand_length"));
  nb::class_<Fingertips>(m, "FingertipRetargeter",
                         "Fingertip-vector retargeting of human keypoints onto one robot hand (the robot config's "
                         "palm and fingertip links; docs/retargeting.md).")
      .def(
          "__init__",
          [](Fingertips* self, const Robot& robot, const std::string& side) {
            const twin::HandSide s = parseSide(side);
            new (self) Fingertips{robot, std::make_shared<retarget::FingertipRetargeter>(
                                             robot.model, retarget::fingertipOptions(*robot.model, s))};
          },
          nb::arg("robot"), nb::arg("side"))
      .def_prop_ro("coordinates", [](const Fingertips& f) { return f.retargeter->coordinates(); },
                   "the hand's independent robot coordinates")
      .def("_retarget", &retargetStream, nb::arg("keypoints"), nb::arg("base"));

  nb::class_<HandMap>(m, "HandMap",
                      "A hand map bound to one hand of a robot: human hand angles straight into robot joint "
                      "targets (docs/hand-maps.md).")
      .def(
          "__init__",
          [](HandMap* self, const std::string& mapping, const Robot& robot, const std::string& side) {
            new (self) HandMap(makeHandMap(mapping, robot, side));
          },
          nb::arg("mapping"), nb::arg("robot"), nb::arg("side"),
           "mapping: a preset name (manus_dg5f_egopi, ...) or a hand map YAML file; side: 'left' or 'right'")
      .def_prop_ro("name", [](const HandMap& h) { return h.map->config().name; })
      .def_prop_ro("input",
                   [](const HandMap& h) {
                     return std::string(h.map->config().input == retarget::HandMapInput::kManus ? "manus"
                                                                                               : "keypoint_angles");
                   },
                   "'manus' (20 Manus ergonomics values, deg) or 'keypoint_angles' (20 angles, rad)")
      .def_prop_ro("coordinates",
                   [](const HandMap& h) {
                     std::vector<int> c;
                     for (int o = 0; o < h.map->outputs(); ++o) c.push_back(h.map->coordinate(o));
                     return c;
                   },
                   "the robot coordinate of each output")
      .def("_map", &mapSamples, nb::arg("values"), nb::arg("base"));

  m.def("_keypoints_to_angles",
        [](const DoubleIn& k, const std::string& side) {
          return perHand(k, side, [](const twin::HandKeypoints& kp, twin::HandSide s, double* out) {
            const retarget::KeypointAngles a = retarget::keypointsToHandAngles(kp, s);
            std::copy(a.angles.begin(), a.angles.end(), out);
            return a.ok;
          });
        },
        nb::arg("keypoints"), nb::arg("side"));
  m.def("_hamer_map_input",
        [](const DoubleIn& k, const std::string& side) {
          return perHand(k, side, [](const twin::HandKeypoints& kp, twin::HandSide s, double* out) {
            const retarget::HamerMapInput a = retarget::hamerMapInput(kp, s);
            std::copy(a.angles.begin(), a.angles.end(), out);
            return a.ok;
          });
        },
        nb::arg("keypoints"), nb::arg("side"));

  nb::class_<ArmIk>(m, "ArmIk",
                    "One arm's inverse kinematics as the replay runs it (damped least squares with joint limits, "
                    "random restarts): tool poses in the arm's base link frame.")
      .def(
          "__init__",
          [](ArmIk* self, const Robot& robot, const std::string& side, const std::string& calibration) {
            new (self) ArmIk(makeArmIk(robot, side, calibration));
          },
          nb::arg("robot"), nb::arg("side"), nb::arg("calibration") = "",
           "calibration: the wrist calibration YAML whose posture anchors the null-space term (default: the "
           "bundled quest_r1pro.yaml)")
      .def_prop_ro("coordinates", [](const ArmIk& a) { return a.ik().coordinates(); }, "the chain's robot coordinates")
      .def_prop_ro("base_link", [](const ArmIk& a) { return a.ik().options().base_link; })
      .def_prop_ro("tip_link", [](const ArmIk& a) { return a.ik().options().tip_link; })
      .def_prop_ro("posture", [](const ArmIk& a) {
        const Eigen::VectorXd& p = a.rig->posture;
        return toNumpy(std::vector<double>(p.data(), p.data() + p.size()), {static_cast<std::size_t>(p.size())});
      }, nb::rv_policy::move, "the robot configuration the replay starts from (nq)")
      .def(
          "forward",
          [](const ArmIk& a, const DoubleIn& q) {
            Eigen::VectorXd chain(a.ik().dof());
            a.ik().extract(configurationOf(*a.robot.model, q, "q"), chain);
            std::vector<double> out(16);
            putPose(a.ik().forward(chain), out.data());
            return toNumpy(std::move(out), {4, 4});
          },
          nb::arg("q"), "X_BaseTool (4, 4) at a robot configuration")
      .def(
          "solve",
          [](const ArmIk& a, const DoubleIn& X, const DoubleIn& seed, bool restarts) {
            const twin::RobotModel& m = *a.robot.model;
            if (X.ndim() != 2 || X.shape(0) != 4 || X.shape(1) != 4) throw nb::value_error("X_base_tool: expected (4, 4)");
            Eigen::VectorXd q = configurationOr(m, seed, a.rig->posture, "seed");
            const Eigen::Isometry3d target = poseFrom(X.data());
            Eigen::VectorXd chain(a.ik().dof()), out(a.ik().dof());
            a.ik().extract(q, chain);
            retarget::IkResult r;
            {
              nb::gil_scoped_release release;
              std::mt19937 rng(1);
              r = a.ik().solve(target, chain, out, restarts ? &rng : nullptr);
            }
            a.ik().insert(out, q);
            return nb::make_tuple(toNumpy(std::vector<double>(q.data(), q.data() + m.nq), {std::size_t(m.nq)}),
                                  r.success, r.position_error, r.orientation_error, r.iterations);
          },
          nb::arg("X_base_tool"), nb::arg("seed"), nb::arg("restarts") = true,
          "Solves for a tool pose (4, 4) in the base link frame from `seed` (nq; empty: the posture): returns "
          "(q (nq), success, position error m, orientation error rad, iterations)");
}

}  // namespace egotwin::python
