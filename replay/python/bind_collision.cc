// egotwin._core.CollisionAudit: the self-collision check of a batch of poses.
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "replay/python/bindings.h"
#include "twin/collision_audit.h"
#include "twin/kinematics.h"

namespace egotwin::python {
namespace {

struct CollisionAudit {
  Robot robot;
  std::shared_ptr<const twin::CollisionAudit> audit;
};

CollisionAudit makeAudit(const Robot& robot, const std::string& allowed_pairs) {
  nb::gil_scoped_release release;
  if (allowed_pairs.empty()) return {robot, std::make_shared<twin::CollisionAudit>(robot.model)};
  return {robot, std::make_shared<twin::CollisionAudit>(robot.model, twin::loadAllowedPairs(allowed_pairs))};
}

// Every audited pair closer than margin in each configuration, flattened:
// frame (M,), pair (M,) into pairs(), distance (M,) m, p_a and p_b (M, 3) m in W.
nb::tuple check(const CollisionAudit& a, const DoubleIn& q, double margin) {
  const twin::RobotModel& m = *a.robot.model;
  const std::size_t n = rowsOf(q, m.nq, "q");
  std::vector<std::int64_t> frame, pair;
  std::vector<double> distance, p_a, p_b;
  {
    nb::gil_scoped_release release;
    std::vector<std::int64_t> pair_of(m.link_name.size() * m.link_name.size(), -1);
    const auto& pairs = a.audit->pairs();
    for (std::size_t k = 0; k < pairs.size(); ++k) pair_of[pairs[k].link_a * m.link_name.size() + pairs[k].link_b] = k;
    twin::KinematicsData data(m);
    twin::CollisionCache cache;
    std::vector<twin::LinkPairDistance> close;
    for (std::size_t i = 0; i < n; ++i) {
      twin::forwardKinematics(m, Eigen::Map<const Eigen::VectorXd>(q.data() + i * m.nq, m.nq), data);
      a.audit->check(data, margin, close, &cache);
      for (const auto& d : close) {
        frame.push_back(i);
        pair.push_back(pair_of[std::min(d.link_a, d.link_b) * m.link_name.size() + std::max(d.link_a, d.link_b)]);
        distance.push_back(d.distance);
        p_a.insert(p_a.end(), d.p_a.data(), d.p_a.data() + 3);
        p_b.insert(p_b.end(), d.p_b.data(), d.p_b.data() + 3);
      }
    }
  }
  const std::size_t count = frame.size();
  return nb::make_tuple(toNumpy(std::move(frame), {count}), toNumpy(std::move(pair), {count}),
                        toNumpy(std::move(distance), {count}), toNumpy(std::move(p_a), {count, 3}),
                        toNumpy(std::move(p_b), {count, 3}));
}

}  // namespace

void bindCollision(nb::module_& m) {
  nb::class_<CollisionAudit>(m, "CollisionAudit",
                             "The collision audit's model of a robot: the hand link pairs it checks "
                             "(finger-finger, finger-palm, hand-hand, hand-body), less the allowed pairs.")
      .def(
          "__init__",
          [](CollisionAudit* self, const Robot& robot, const std::string& allowed) {
            new (self) CollisionAudit(makeAudit(robot, allowed));
          },
          nb::arg("robot"), nb::arg("allowed_pairs") = "",
           "allowed_pairs: an allowed-pairs YAML file (default: the one the robot config names)")
      .def_prop_ro(
          "pairs",
          [](const CollisionAudit& a) {
            std::vector<std::tuple<std::string, std::string, std::string>> out;
            const auto& names = a.robot.model->link_name;
            for (const auto& p : a.audit->pairs())
              out.emplace_back(names[p.link_a], names[p.link_b], twin::toString(p.kind));
            return out;
          },
          "(link_a, link_b, kind) per audited pair")
      .def_prop_ro("allowed_count", [](const CollisionAudit& a) { return a.audit->allowedCount(); })
      .def("_check", &check, nb::arg("q"), nb::arg("margin"));
}

}  // namespace egotwin::python
