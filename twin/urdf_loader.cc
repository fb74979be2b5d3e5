#include "twin/urdf_loader.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "twin/errors.h"

namespace egotwin::twin {

namespace {

// Collects what urdfdom reports through console_bridge so that it can go
// into the error message instead of stderr.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines_ += (lines_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return lines_; }

 private:
  std::string lines_;
};

struct XmlIndex {
  std::vector<std::pair<std::string, int>> links;   // in document order
  std::vector<std::pair<std::string, int>> joints;
  std::map<std::string, int> link_line, joint_line;
};

std::string where(const char* kind, const std::string& name, int line) {
  std::string s = std::string(kind) + " '" + name + "'";
  if (line > 0) s += " (line " + std::to_string(line) + ")";
  return s;
}

// Structural checks that urdfdom reports poorly or not at all, with lines.
XmlIndex indexAndCheck(const std::string& xml, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw ModelError(path, "line " + std::to_string(doc.ErrorLineNum()),
                     std::string("malformed XML: ") + doc.ErrorStr());
  const auto* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw ModelError(path, "document", "expected a <robot> root element");

  XmlIndex index;
  for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (name == nullptr)
      throw ModelError(path, "<link> (line " + std::to_string(e->GetLineNum()) + ")",
                       "expected a name attribute");
    if (index.link_line.count(name))
      throw ModelError(path, where("link", name, e->GetLineNum()),
                       "declared twice (first at line " + std::to_string(index.link_line[name]) + ")");
    index.links.emplace_back(name, e->GetLineNum());
    index.link_line[name] = e->GetLineNum();
  }
  std::map<std::string, std::string> parent_of;  // child link -> joint
  std::map<std::string, std::string> parent_link;  // child link -> parent link
  for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    const int line = e->GetLineNum();
    if (name == nullptr)
      throw ModelError(path, "<joint> (line " + std::to_string(line) + ")",
                       "expected a name attribute");
    if (index.joint_line.count(name))
      throw ModelError(path, where("joint", name, line),
                       "declared twice (first at line " + std::to_string(index.joint_line[name]) + ")");
    index.joints.emplace_back(name, line);
    index.joint_line[name] = line;
    for (const char* tag : {"parent", "child"}) {
      const auto* t = e->FirstChildElement(tag);
      const char* link = t ? t->Attribute("link") : nullptr;
      if (link == nullptr)
        throw ModelError(path, where("joint", name, line),
                         std::string("expected <") + tag + " link=\"...\"/>");
      if (!index.link_line.count(link))
        throw ModelError(path, where("joint", name, line),
                         std::string(tag) + " link '" + link + "' is not declared");
    }
    // urdfdom rejects non-numbers without naming the line; say where.
    for (const auto& [tag, attrs] : std::vector<std::pair<const char*, std::vector<const char*>>>{
             {"limit", {"lower", "upper", "effort", "velocity"}},
             {"origin", {"xyz", "rpy"}},
             {"axis", {"xyz"}},
             {"mimic", {"multiplier", "offset"}}}) {
      const auto* t = e->FirstChildElement(tag);
      if (t == nullptr) continue;
      for (const char* attr : attrs) {
        const char* value = t->Attribute(attr);
        if (value == nullptr) continue;
        std::istringstream in(value);
        std::string token;
        while (in >> token) {
          char* end = nullptr;
          const double v = std::strtod(token.c_str(), &end);
          if (end == token.c_str() || *end != '\0' || !std::isfinite(v))
            throw ModelError(path, where("joint", name, line),
                             std::string("<") + tag + " " + attr + "=\"" + value +
                                 "\">: expected finite numbers");
        }
      }
    }
    const std::string child = e->FirstChildElement("child")->Attribute("link");
    if (parent_of.count(child))
      throw ModelError(path, where("joint", name, line),
                       "link '" + child + "' is already the child of joint '" + parent_of[child] +
                           "': a link has one parent joint in a tree");
    parent_of[child] = name;
    parent_link[child] = e->FirstChildElement("parent")->Attribute("link");
  }
  // With one parent per link, a cycle shows as links that never reach a root.
  for (const auto& [link, line] : index.links) {
    std::string at = link;
    std::set<std::string> seen{at};
    while (parent_link.count(at)) {
      at = parent_link[at];
      if (!seen.insert(at).second)
        throw ModelError(path, where("joint", parent_of[link], index.joint_line[parent_of[link]]),
                         "joint cycle through link '" + at + "': expected a tree of links");
    }
  }
  return index;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() << p.position.x, p.position.y, p.position.z;
  return X;
}

bool finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

void requireFinite(bool ok, const std::string& path, const std::string& element,
                   const std::string& field) {
  if (!ok) throw ModelError(path, element, field + " must be a finite number");
}

struct GeometryContext {
  const std::string& path;
  const UrdfOptions& options;
  MeshCache& cache;
  std::vector<std::string>& sources;
  std::vector<std::string>& warnings;
};

// Returns false when a missing mesh was skipped under allow_missing_meshes.
bool convertGeometry(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
                     const std::string& element, const char* role, GeometryContext& ctx,
                     Geometry& out) {
  out.X_LG = toIsometry(origin);
  requireFinite(finite(out.X_LG), ctx.path, element, std::string(role) + " <origin>");
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      out.kind = GeometryKind::kBox;
      out.size << b.dim.x, b.dim.y, b.dim.z;
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      out.kind = GeometryKind::kCylinder;
      out.size << c.radius, c.radius, c.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(*g);
      out.kind = GeometryKind::kSphere;
      out.size.setConstant(s.radius);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      out.kind = GeometryKind::kMesh;
      out.size << m.scale.x, m.scale.y, m.scale.z;
      out.mesh_uri = m.filename;
      out.mesh_path = ctx.options.model_path.resolve(m.filename, ctx.path, element);
      std::string problem;
      if (!std::filesystem::is_regular_file(out.mesh_path)) {
        problem = std::string(role) + " mesh file '" + m.filename + "' not found (looked at " +
                  out.mesh_path + ")";
      } else {
        try {
          out.mesh = ctx.cache.get(out.mesh_path, out.size);
        } catch (const ModelError& e) {
          problem = std::string(role) + " mesh file '" + m.filename + "' unusable: " + e.what();
        }
      }
      if (!problem.empty()) {
        if (!ctx.options.allow_missing_meshes)
          throw ModelError(ctx.path, element,
                           problem + "; --allow-missing-meshes loads the link without it");
        ctx.warnings.push_back(ctx.path + ": " + element + ": " + problem +
                               "; loaded without this geometry");
        return false;
      }
      if (std::find(ctx.sources.begin(), ctx.sources.end(), out.mesh_path) == ctx.sources.end())
        ctx.sources.push_back(out.mesh_path);
      break;
    }
  }
  requireFinite(out.size.allFinite(), ctx.path, element, std::string(role) + " geometry size");
  return true;
}

JointType convertType(int type, const std::string& path, const std::string& element) {
  switch (type) {
    case urdf::Joint::FIXED: return JointType::kFixed;
    case urdf::Joint::REVOLUTE: return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS: return JointType::kContinuous;
    case urdf::Joint::PRISMATIC: return JointType::kPrismatic;
    default:
      throw ModelError(path, element,
                       "unsupported joint type: expected fixed, revolute, continuous or prismatic "
                       "(the twin has a fixed base)");
  }
}

// One <link>: its inertial, visuals and collisions, checked.
LinkDesc convertLink(const urdf::ModelInterface& model, const std::string& name, int line, GeometryContext& ctx) {
  const std::string& path = ctx.path;
  const auto link = model.getLink(name);
  LinkDesc l;
  l.name = name;
  l.source = path;
  l.line = line;
  const std::string element = where("link", name, line);
  if (!link) throw ModelError(path, element, "not a link of the robot (urdfdom did not take it)");
  if (link->inertial) {
    const auto& in = *link->inertial;
    l.inertial.present = true;
    l.inertial.mass = in.mass;
    l.inertial.X_LCom = toIsometry(in.origin);
    l.inertial.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    requireFinite(std::isfinite(in.mass) && l.inertial.inertia.allFinite() &&
                      finite(l.inertial.X_LCom),
                  path, element, "<inertial>");
    if (in.mass < 0) throw ModelError(path, element, "<mass> must not be negative");
  }
  for (const auto& v : link->visual_array) {
    if (!v || !v->geometry) continue;
    Geometry g;
    if (!convertGeometry(v->geometry, v->origin, element, "visual", ctx, g)) continue;
    g.material = v->material_name;
    if (v->material) {
      const auto& c = v->material->color;
      g.color = Rgba{c.r, c.g, c.b, c.a};
    } else if (!v->material_name.empty()) {
      if (const auto m = model.getMaterial(v->material_name))
        g.color = Rgba{m->color.r, m->color.g, m->color.b, m->color.a};
    }
    l.visuals.push_back(std::move(g));
  }
  for (const auto& c : link->collision_array) {
    if (!c || !c->geometry) continue;
    Geometry g;
    if (convertGeometry(c->geometry, c->origin, element, "collision", ctx, g))
      l.collisions.push_back(std::move(g));
  }
  return l;
}

// One <joint>: type, frame, axis, limits, dynamics and mimic, checked.
JointDesc convertJoint(const urdf::ModelInterface& model, const std::string& name, int line, const std::string& path) {
  const auto joint = model.getJoint(name);
  const std::string element = where("joint", name, line);
  // Our index reads every <joint name>; urdfdom only the robot's own.
  if (!joint) throw ModelError(path, element, "not a joint of the robot (urdfdom did not take it)");
  JointDesc j;
  j.name = name;
  j.source = path;
  j.line = line;
  j.type = convertType(joint->type, path, element);
  j.parent = joint->parent_link_name;
  j.child = joint->child_link_name;
  j.X_PJ = toIsometry(joint->parent_to_joint_origin_transform);
  requireFinite(finite(j.X_PJ), path, element, "<origin>");
  if (j.type != JointType::kFixed) {
    j.axis << joint->axis.x, joint->axis.y, joint->axis.z;
    requireFinite(j.axis.allFinite(), path, element, "<axis>");
    if (j.axis.norm() < 1e-12) throw ModelError(path, element, "<axis> must not be zero");
    j.axis.normalize();
  }
  if (joint->limits) {
    j.effort = joint->limits->effort;
    j.velocity = joint->limits->velocity;
    requireFinite(std::isfinite(j.effort) && std::isfinite(j.velocity), path, element,
                  "<limit> effort and velocity");
    if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
      j.lower = joint->limits->lower;
      j.upper = joint->limits->upper;
      requireFinite(std::isfinite(j.lower), path, element, "<limit lower>");
      requireFinite(std::isfinite(j.upper), path, element, "<limit upper>");
      if (j.lower > j.upper)
        throw ModelError(path, element,
                         "<limit> lower (" + std::to_string(j.lower) + ") exceeds upper (" +
                             std::to_string(j.upper) + ")");
    }
  } else if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
    throw ModelError(path, element, "a revolute or prismatic joint needs a <limit>");
  }
  if (joint->dynamics) {
    j.damping = joint->dynamics->damping;
    j.friction = joint->dynamics->friction;
  }
  if (joint->mimic) {
    j.mimic = Mimic{joint->mimic->joint_name, joint->mimic->multiplier, joint->mimic->offset};
    requireFinite(std::isfinite(j.mimic->multiplier) && std::isfinite(j.mimic->offset), path,
                  element, "<mimic> multiplier and offset");
  }
  return j;
}

}  // namespace

RobotDescription parseUrdf(const std::string& xml, const std::string& path,
                           const UrdfOptions& options) {
  const XmlIndex index = indexAndCheck(xml, path);

  urdf::ModelInterfaceSharedPtr model;
  std::string urdf_log;
  {
    CapturedLog log;
    model = urdf::parseURDF(xml);
    urdf_log = log.text();
  }
  if (!model) throw ModelError(path, "", "not a valid URDF: " + (urdf_log.empty() ? "urdfdom rejected it" : urdf_log));

  MeshCache local_cache;
  RobotDescription d;
  d.name = model->getName();
  d.sources.push_back(path);
  GeometryContext ctx{path, options, options.mesh_cache ? *options.mesh_cache : local_cache,
                      d.sources, d.warnings};

  for (const auto& [name, line] : index.links) d.links.push_back(convertLink(*model, name, line, ctx));
  for (const auto& [name, line] : index.joints) d.joints.push_back(convertJoint(*model, name, line, path));

  for (const auto& j : d.joints) {
    if (!j.mimic) continue;
    const std::string element = where("joint", j.name, j.line);
    const JointDesc* leader = d.findJoint(j.mimic->joint);
    if (leader == nullptr)
      throw ModelError(path, element, "<mimic joint='" + j.mimic->joint + "'> names no joint");
    if (leader->type == JointType::kFixed || leader->mimic)
      throw ModelError(path, element,
                       "<mimic> leader '" + leader->name + "' must be a movable joint that mimics none");
    if (j.type == JointType::kFixed) throw ModelError(path, element, "a fixed joint cannot mimic");
  }
  d.rootLink();  // exactly one root, or a clear error
  return d;
}

RobotDescription loadUrdf(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, "", "cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseUrdf(ss.str(), path, options);
}

}  // namespace egotwin::twin
