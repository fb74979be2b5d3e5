#include "twin/urdf_writer.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace egotwin::twin {
namespace {

// XML attribute text: the five characters XML reserves, escaped.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// Doubles that read back to the same bits.
struct Writer {
  std::ostringstream out;
  Writer() { out << std::setprecision(std::numeric_limits<double>::max_digits10); }

  void vec(const Eigen::Vector3d& v) { out << v.x() << ' ' << v.y() << ' ' << v.z(); }

  // URDF's rpy: fixed axes X, then Y, then Z, so R = Rz(yaw) Ry(pitch) Rx(roll).
  void origin(const Eigen::Isometry3d& X, const std::string& indent) {
    const Eigen::Matrix3d R = X.linear();
    // atan2 keeps the pitch exact near +-90 degrees, where asin loses half
    // the digits; the roll comes from R with yaw and pitch taken out, which
    // stays well conditioned there too (at the lock the yaw is 0).
    const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
    const double pitch = std::atan2(-R(2, 0), cos_pitch) + 0.0;  // + 0.0: no "-0" in the file
    const double yaw = cos_pitch > 1e-12 ? std::atan2(R(1, 0), R(0, 0)) + 0.0 : 0.0;
    const Eigen::Matrix3d M = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix()
                                  .transpose() *
                              R;
    const double roll = std::atan2(M(2, 1), M(1, 1)) + 0.0;
    out << indent << "<origin xyz=\"";
    vec(X.translation());
    out << "\" rpy=\"" << roll << ' ' << pitch << ' ' << yaw << "\"/>\n";
  }

  void geometry(const Geometry& g, const std::string& tag, const std::string& name, const std::string& indent) {
    out << indent << '<' << tag << " name=\"" << escaped(name) << "\">\n";
    origin(g.X_LG, indent + "  ");
    out << indent << "  <geometry>";
    switch (g.kind) {
      case GeometryKind::kBox:
        out << "<box size=\"";
        vec(g.size);
        out << "\"/>";
        break;
      case GeometryKind::kCylinder:
        out << "<cylinder radius=\"" << g.size.x() << "\" length=\"" << g.size.z() << "\"/>";
        break;
      case GeometryKind::kSphere:
        out << "<sphere radius=\"" << g.size.x() << "\"/>";
        break;
      case GeometryKind::kMesh:
        out << "<mesh filename=\"" << escaped(g.mesh_path.empty() ? g.mesh_uri : g.mesh_path) << "\" scale=\"";
        vec(g.size);
        out << "\"/>";
        break;
    }
    out << "</geometry>\n";
    if (tag == "visual" && g.color) {
      const Rgba& c = *g.color;
      out << indent << "  <material name=\"" << escaped(name) << "\"><color rgba=\"" << c[0] << ' ' << c[1] << ' '
          << c[2] << ' ' << c[3] << "\"/></material>\n";
    }
    out << indent << "</" << tag << ">\n";
  }

  void link(const RobotModel& m, int l) {
    const std::string& name = m.link_name[l];
    out << "  <link name=\"" << escaped(name) << "\">\n";
    const Inertial& in = m.link_inertial[l];
    if (in.present) {
      out << "    <inertial>\n";
      origin(in.X_LCom, "      ");
      const Eigen::Matrix3d& I = in.inertia;
      out << "      <mass value=\"" << in.mass << "\"/>\n"
          << "      <inertia ixx=\"" << I(0, 0) << "\" ixy=\"" << I(0, 1) << "\" ixz=\"" << I(0, 2) << "\" iyy=\""
          << I(1, 1) << "\" iyz=\"" << I(1, 2) << "\" izz=\"" << I(2, 2) << "\"/>\n"
          << "    </inertial>\n";
    }
    for (std::size_t i = 0; i < m.link_visuals[l].size(); ++i)
      geometry(m.link_visuals[l][i], "visual", name + "_visual_" + std::to_string(i), "    ");
    for (std::size_t i = 0; i < m.link_collisions[l].size(); ++i)
      geometry(m.link_collisions[l][i], "collision", name + "_collision_" + std::to_string(i), "    ");
    out << "  </link>\n";
  }

  void joint(const RobotModel& m, int j) {
    out << "  <joint name=\"" << escaped(m.joint_name[j]) << "\" type=\"" << toString(m.joint_type[j]) << "\">\n"
        << "    <parent link=\"" << escaped(m.link_name[m.joint_parent[j]]) << "\"/>\n"
        << "    <child link=\"" << escaped(m.link_name[m.joint_child[j]]) << "\"/>\n";
    origin(m.joint_X_PJ[j], "    ");
    const int c = m.joint_q[j];
    if (c >= 0) {
      out << "    <axis xyz=\"";
      vec(m.joint_axis[j]);
      out << "\"/>\n    <limit";
      if (m.joint_type[j] != JointType::kContinuous)
        out << " lower=\"" << m.q_lower[c] << "\" upper=\"" << m.q_upper[c] << '"';
      out << " effort=\"" << m.joint_effort[j] << "\" velocity=\"" << m.joint_velocity[j] << "\"/>\n";
      if (m.joint_damping[j] != 0) out << "    <dynamics damping=\"" << m.joint_damping[j] << "\"/>\n";
      if (m.isMimic(c))
        out << "    <mimic joint=\"" << escaped(m.joint_name[m.q_joint[m.q_mimic_leader[c]]]) << "\" multiplier=\""
            << m.q_mimic_multiplier[c] << "\" offset=\"" << m.q_mimic_offset[c] << "\"/>\n";
    }
    out << "  </joint>\n";
  }
};

}  // namespace

std::string writeUrdf(const RobotModel& model) {
  Writer w;
  w.out << "<?xml version=\"1.0\"?>\n<!-- " << escaped(model.name)
        << ": written by egotwin from its compiled model (twin/urdf_writer.h) -->\n"
        << "<robot name=\"" << escaped(model.name) << "\">\n";
  for (std::size_t l = 0; l < model.link_name.size(); ++l) w.link(model, static_cast<int>(l));
  for (std::size_t j = 0; j < model.joint_name.size(); ++j) w.joint(model, static_cast<int>(j));
  w.out << "</robot>\n";
  return w.out.str();
}

}  // namespace egotwin::twin
