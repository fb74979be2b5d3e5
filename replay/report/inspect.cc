#include "replay/report/inspect.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "twin/bullet_world.h"
#include "twin/collision_audit.h"

namespace egotwin::replay {

using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d rpy = X.linear().eulerAngles(2, 1, 0).reverse();
  return {{"xyz", vec(X.translation())}, {"rpy", vec(rpy)}};
}

// JSON has no infinity: continuous joints report null limits.
json limit(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::size_t triangles(const std::vector<twin::Geometry>& geometry) {
  std::size_t n = 0;
  for (const auto& g : geometry)
    if (g.mesh) n += g.mesh->triangleCount();
  return n;
}

}  // namespace

json inspectReport(const twin::RobotModel& m) {
  json report;
  report["name"] = m.name;

  json joints = json::array();
  std::map<std::string, int> type_count;
  int mimic_count = 0;
  for (std::size_t j = 0; j < m.joint_name.size(); ++j) {
    const int c = m.joint_q[j];
    json e = {{"name", m.joint_name[j]},
              {"type", twin::toString(m.joint_type[j])},
              {"parent", m.link_name[m.joint_parent[j]]},
              {"child", m.link_name[m.joint_child[j]]},
              {"axis", vec(m.joint_axis[j])},
              {"lower", c >= 0 ? limit(m.q_lower[c]) : json(0.0)},
              {"upper", c >= 0 ? limit(m.q_upper[c]) : json(0.0)},
              {"effort", m.joint_effort[j]},
              {"velocity", m.joint_velocity[j]},
              {"mimic", nullptr}};
    if (c >= 0 && m.isMimic(c)) {
      e["mimic"] = {{"joint", m.joint_name[m.q_joint[m.q_mimic_leader[c]]]},
                    {"multiplier", m.q_mimic_multiplier[c]},
                    {"offset", m.q_mimic_offset[c]}};
      ++mimic_count;
    }
    ++type_count[twin::toString(m.joint_type[j])];
    joints.push_back(std::move(e));
  }
  report["joints"] = std::move(joints);

  json links = json::array();
  std::set<const twin::TriangleMesh*> meshes;
  std::size_t visual_triangles = 0, collision_triangles = 0;
  for (std::size_t l = 0; l < m.link_name.size(); ++l) {
    const auto vt = triangles(m.link_visuals[l]), ct = triangles(m.link_collisions[l]);
    visual_triangles += vt;
    collision_triangles += ct;
    for (const auto* list : {&m.link_visuals[l], &m.link_collisions[l]})
      for (const auto& g : *list)
        if (g.mesh) meshes.insert(g.mesh.get());
    links.push_back({{"name", m.link_name[l]},
                     {"parent", m.link_parent[l] >= 0 ? json(m.link_name[m.link_parent[l]]) : json(nullptr)},
                     {"mass", m.link_inertial[l].mass},
                     {"visuals", m.link_visuals[l].size()},
                     {"collisions", m.link_collisions[l].size()},
                     {"visual_triangles", vt},
                     {"collision_triangles", ct}});
  }
  report["links"] = std::move(links);

  json groups = json::object();
  for (const auto& [name, coords] : m.groups) groups[name] = coords.size();
  report["groups"] = std::move(groups);

  json cameras = json::array();
  for (std::size_t i = 0; i < m.cameras.size(); ++i) {
    const auto& c = m.cameras[i];
    json e = {{"name", c.name}, {"model", twin::toString(c.model)}, {"parent", c.parent},
              {"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy},
              {"cx", c.cx}, {"cy", c.cy}, {"distortion", c.distortion}, {"pose", pose(c.X_LC)}};
    if (c.model == twin::CameraModel::kFisheye) e["fov_deg"] = c.fov_deg;
    cameras.push_back(std::move(e));
  }
  report["cameras"] = std::move(cameras);
  report["frames"] = m.frame_name;

  json counts = {{"links", m.link_name.size()}, {"joints", m.joint_name.size()},
                 {"dof", m.nq}, {"independent_dof", m.nq - mimic_count}, {"mimic", mimic_count},
                 {"meshes", meshes.size()}, {"visual_triangles", visual_triangles},
                 {"collision_triangles", collision_triangles}};
  for (const char* t : {"fixed", "revolute", "continuous", "prismatic"}) counts[t] = type_count[t];
  report["counts"] = std::move(counts);
  report["mass"] = m.totalMass();
  report["sources"] = m.sources;
  report["warnings"] = m.warnings;
  return report;
}

std::string inspectText(const json& r) {
  std::ostringstream out;
  const auto& c = r["counts"];
  out << "robot " << r["name"].get<std::string>() << "\n"
      << "  links " << c["links"] << ", joints " << c["joints"] << " (revolute " << c["revolute"]
      << ", continuous " << c["continuous"] << ", prismatic " << c["prismatic"] << ", fixed "
      << c["fixed"] << "), dof " << c["dof"] << " (" << c["mimic"] << " mimic)\n"
      << "  mass " << std::fixed << std::setprecision(3) << r["mass"].get<double>() << " kg, "
      << c["meshes"] << " meshes, " << c["visual_triangles"] << " visual and "
      << c["collision_triangles"] << " collision triangles\n";
  out << "  groups:";
  if (r["groups"].empty()) out << " none";
  for (const auto& [name, n] : r["groups"].items()) out << " " << name << " " << n;
  out << "\n";
  for (const auto& cam : r["cameras"]) {
    out << "  camera " << cam["name"].get<std::string>() << ": " << cam["model"].get<std::string>()
        << " " << cam["width"] << "x" << cam["height"] << " on " << cam["parent"].get<std::string>();
    if (cam.contains("fov_deg")) out << ", " << cam["fov_deg"].get<double>() << " deg";
    out << "\n";
  }
  out << "  sources: " << r["sources"].size() << " files\n";
  for (const auto& w : r["warnings"]) out << "  warning: " << w.get<std::string>() << "\n";
  return out.str();
}

json collisionPairsReport(std::shared_ptr<const twin::RobotModel> model) {
  const twin::RobotModel& m = *model;
  json self = json::array();
  for (const auto& [a, b] : twin::handSelfContactPairs(m)) self.push_back({m.link_name[a], m.link_name[b]});
  json audited = json::array();
  const twin::CollisionAudit audit(model);
  for (const twin::AuditPair& p : audit.pairs())
    audited.push_back({{"a", m.link_name[p.link_a]}, {"b", m.link_name[p.link_b]}, {"kind", twin::toString(p.kind)}});
  return {{"self_contact_pairs", self}, {"audit_pairs", audited}, {"allowed_pairs", audit.allowedCount()}};
}

}  // namespace egotwin::replay
