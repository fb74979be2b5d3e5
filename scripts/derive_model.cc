// egotwin-derive-model: writes one of the project's embedded models from a
// vendor URDF. The kinematics and inertia are the vendor's figures, carried
// over number by number (joint origins, axes, limits, mimic, masses); the
// geometry is the project's own: each link's collision mesh is replaced by
// a box or a capsule (a cylinder and two spheres) fitted to it, used for
// both collision and visuals. docs/models.md says how and why.
//
//   egotwin-derive-model VENDOR.urdf --out OUT.urdf [--drop LINK]...
//       [--model-path DIR]... [--cite TEXT] [--shrink LINK=FACTOR]...
//       [--clip LINK:AXIS<VALUE | LINK:AXIS>VALUE]... [--split LINK:AXIS=VALUE]... [--box LINK]...
#include <CLI/CLI.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "twin/errors.h"
#include "twin/robot_description.h"
#include "twin/urdf_loader.h"

namespace {

using egotwin::twin::Geometry;
using egotwin::twin::GeometryKind;
using egotwin::twin::JointType;
using egotwin::twin::LinkDesc;
using egotwin::twin::Rgba;

std::string num(double v) {
  if (std::abs(v) < 1e-15) v = 0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // Shortest form that reads back to the same double.
  for (int precision = 6; precision < 17; ++precision) {
    char shorter[40];
    std::snprintf(shorter, sizeof shorter, "%.*g", precision, v);
    if (std::strtod(shorter, nullptr) == v) return shorter;
  }
  return buf;
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d rpyOf(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  if (std::hypot(R(0, 0), R(1, 0)) < 1e-12)  // gimbal lock: put it all in roll
    return {std::atan2(-R(1, 2), R(1, 1)), pitch, 0};
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

std::string origin(const Eigen::Isometry3d& X) {
  return "<origin xyz=\"" + vec(X.translation()) + "\" rpy=\"" + vec(rpyOf(X.linear())) + "\"/>";
}

// The link's collision points in its own frame (visual points where it has no collision mesh).
std::vector<Eigen::Vector3d> linkPoints(const LinkDesc& link) {
  std::vector<Eigen::Vector3d> points;
  for (const auto* set : {&link.collisions, &link.visuals}) {
    for (const Geometry& g : *set)
      if (g.kind == GeometryKind::kMesh && g.mesh)
        for (const auto& part : g.mesh->parts)
          for (const auto& v : part.vertices) points.push_back(g.X_LG * v.cast<double>());
    if (!points.empty()) break;
  }
  return points;
}

struct Bounds {
  Eigen::Matrix3d axes;  // columns, major extent first
  Eigen::Vector3d lo, hi;
  double volume() const { return (hi - lo).prod(); }
};

// The points' bounds along `axes`, with the axes reordered by extent.
Bounds boundsAlong(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& p : points) {
    const Eigen::Vector3d a = axes.transpose() * p;
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(a);
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return hi[i] - lo[i] > hi[j] - lo[j]; });
  Bounds b;
  for (int k = 0; k < 3; ++k) {
    b.axes.col(k) = axes.col(order[k]);
    b.lo[k] = lo[order[k]];
    b.hi[k] = hi[order[k]];
  }
  if (b.axes.determinant() < 0) {  // keep a rotation: flip the minor axis
    b.axes.col(2) = -b.axes.col(2);
    std::swap(b.lo[2], b.hi[2]);
    b.lo[2] = -b.lo[2];
    b.hi[2] = -b.hi[2];
  }
  return b;
}

// A box, or a capsule for an elongated link, fitted to the points: along
// the link's own axes or the points' principal axes, whichever bounds them
// tighter (the link's axes where it is within 10%: they read better), with
// extents from the bounds. `shrink` scales the cross-section (palms whose
// bounds enclose the finger roots).
std::vector<Geometry> fit(const std::vector<Eigen::Vector3d>& points, double shrink, bool box_only) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
  const Bounds own = boundsAlong(points, Eigen::Matrix3d::Identity());
  const Bounds principal = boundsAlong(points, eigen.eigenvectors());
  const Bounds& b = principal.volume() < 0.9 * own.volume() ? principal : own;
  const Eigen::Matrix3d& axes = b.axes;
  const Eigen::Vector3d extent = b.hi - b.lo;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = axes;
  X.translation() = axes * ((b.lo + b.hi) / 2);

  std::vector<Geometry> pieces;
  const double radius = shrink * (extent.y() + extent.z()) / 4;
  if (box_only || extent.x() < 1.4 * extent.y()) {
    Geometry box;
    box.kind = GeometryKind::kBox;
    box.X_LG = X;
    box.size = {extent.x(), shrink * extent.y(), shrink * extent.z()};
    pieces.push_back(box);
    return pieces;
  }
  // Capsule along the major axis, its caps at the bounds.
  const double length = extent.x() - 2 * radius;
  Eigen::Isometry3d X_cyl = X;  // URDF cylinders run along z
  X_cyl.linear() = axes * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Geometry cylinder;
  cylinder.kind = GeometryKind::kCylinder;
  cylinder.X_LG = X_cyl;
  cylinder.size = {radius, radius, length};
  pieces.push_back(cylinder);
  for (double side : {-1.0, 1.0}) {
    Geometry sphere;
    sphere.kind = GeometryKind::kSphere;
    sphere.X_LG = Eigen::Isometry3d::Identity();
    sphere.X_LG.translation() = X * Eigen::Vector3d(side * length / 2, 0, 0);
    sphere.size = Eigen::Vector3d::Constant(radius);
    pieces.push_back(sphere);
  }
  return pieces;
}

// The colour a link shows in the vendor's visuals: its URDF material, else
// the mesh materials weighted by triangle count, else grey.
Rgba colourOf(const LinkDesc& link) {
  double sum[4] = {0, 0, 0, 0}, weight = 0;
  for (const Geometry& g : link.visuals) {
    if (g.color) return *g.color;
    if (!g.mesh) continue;
    for (const auto& part : g.mesh->parts) {
      if (!part.color) continue;
      const double w = static_cast<double>(part.indices.size());
      for (int i = 0; i < 4; ++i) sum[i] += w * (*part.color)[i];
      weight += w;
    }
  }
  if (weight == 0) return {0.6f, 0.6f, 0.62f, 1.0f};
  return {float(sum[0] / weight), float(sum[1] / weight), float(sum[2] / weight), float(sum[3] / weight)};
}

std::string geometryXml(const Geometry& g) {
  switch (g.kind) {
    case GeometryKind::kBox: return "<box size=\"" + vec(g.size) + "\"/>";
    case GeometryKind::kCylinder:
      return "<cylinder radius=\"" + num(g.size.x()) + "\" length=\"" + num(g.size.z()) + "\"/>";
    case GeometryKind::kSphere: return "<sphere radius=\"" + num(g.size.x()) + "\"/>";
    case GeometryKind::kMesh: break;
  }
  throw std::logic_error("fitted geometry is never a mesh");
}

// Rounds fitted sizes and poses to 0.1 mm: they are estimates, and short
// numbers keep the file readable.
double mm(double v) { return std::round(v * 1e4) / 1e4; }
Geometry rounded(Geometry g) {
  for (int i = 0; i < 3; ++i) g.size[i] = mm(g.size[i]);
  g.X_LG.translation() = g.X_LG.translation().unaryExpr(&mm);
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes an embedded egotwin model from a vendor URDF: the vendor's kinematics and inertia, fitted primitive geometry."};
  std::string input, output, cite;
  std::vector<std::string> drop, model_path, shrink_args;
  app.add_option("urdf", input, "vendor URDF")->required()->check(CLI::ExistingFile);
  app.add_option("--out", output, "URDF to write")->required();
  app.add_option("--drop", drop, "remove this link and everything below it");
  app.add_option("--model-path", model_path, "folders searched for package:// meshes");
  app.add_option("--cite", cite, "where the vendor figures come from, for the file's header");
  app.add_option("--shrink", shrink_args, "LINK=FACTOR: scale a fitted box's or capsule's cross-section");
  std::vector<std::string> clip_args, split_args;
  std::set<std::string> boxes;
  app.add_option("--box", boxes, "LINK: fit a box even where the link is elongated (palms)");
  app.add_option("--split", split_args,
                 "LINK:AXIS=VALUE: fit that link as two pieces, its mesh either side of the plane");
  app.add_option("--clip", clip_args,
                 "LINK:AXIS<VALUE or LINK:AXIS>VALUE (AXIS x, y or z of the link frame, VALUE in m): "
                 "fit that link to the part of its mesh on that side only");
  CLI11_PARSE(app, argc, argv);
  try {
    egotwin::twin::UrdfOptions options;
    options.model_path = egotwin::twin::ModelPath::fromEnvironment(model_path);
    egotwin::twin::RobotDescription d = egotwin::twin::loadUrdf(input, options);
    for (const auto& link : drop) d.removeSubtree(link);
    std::map<std::string, double> shrink;
    for (const auto& s : shrink_args) {
      const auto eq = s.find('=');
      if (eq == std::string::npos) throw std::runtime_error("--shrink wants LINK=FACTOR, got " + s);
      shrink[s.substr(0, eq)] = std::stod(s.substr(eq + 1));
    }

    // Splits: link -> (axis, value): the link is fitted as two pieces, one each side.
    std::multimap<std::string, std::pair<int, double>> splits;
    for (const auto& c : split_args) {
      const auto colon = c.find(':');
      if (colon == std::string::npos || c.size() < colon + 4 || c[colon + 2] != '=' ||
          std::string("xyz").find(c[colon + 1]) == std::string::npos)
        throw std::runtime_error("--split wants LINK:AXIS=VALUE, got " + c);
      splits.emplace(c.substr(0, colon), std::pair{static_cast<int>(std::string("xyz").find(c[colon + 1])),
                                                   std::stod(c.substr(colon + 3))});
    }
    // Clips: link -> (axis, sign, value); a point p is kept where sign * (p[axis] - value) <= 0.
    struct Clip { int axis; double sign, value; };
    std::multimap<std::string, Clip> clips;
    for (const auto& c : clip_args) {
      const auto colon = c.find(':');
      const auto op = c.find_first_of("<>", colon == std::string::npos ? 0 : colon);
      if (colon == std::string::npos || op != colon + 2 || std::string("xyz").find(c[colon + 1]) == std::string::npos)
        throw std::runtime_error("--clip wants LINK:AXIS<VALUE or LINK:AXIS>VALUE, got " + c);
      clips.emplace(c.substr(0, colon), Clip{static_cast<int>(std::string("xyz").find(c[colon + 1])),
                                             c[op] == '<' ? 1.0 : -1.0, std::stod(c.substr(op + 1))});
    }
    for (const auto& [link, clip] : clips)
      if (!d.findLink(link)) throw std::runtime_error("--clip: no link '" + link + "'");
    for (const auto& link : boxes)
      if (!d.findLink(link)) throw std::runtime_error("--box: no link '" + link + "'");
    for (const auto& [link, factor] : shrink)
      if (!d.findLink(link)) throw std::runtime_error("--shrink: no link '" + link + "'");

    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n"
        << "<!-- egotwin embedded model, written by egotwin-derive-model (docs/models.md).\n"
        << "     Joint origins, axes, limits, mimic terms and inertials are the vendor's\n"
        << "     figures" << (cite.empty() ? "" : ", from " + cite) << ".\n"
        << "     Geometry is egotwin's own: a box or a capsule per link, fitted to the\n"
        << "     bounds of the vendor's collision mesh. -->\n"
        << "<robot name=\"" << d.name << "\">\n";
    for (const LinkDesc& link : d.links) {
      xml << "  <link name=\"" << link.name << "\">\n";
      if (link.inertial.present) {
        const auto& in = link.inertial;
        const Eigen::Matrix3d& I = in.inertia;
        xml << "    <inertial>\n      " << origin(in.X_LCom) << "\n"
            << "      <mass value=\"" << num(in.mass) << "\"/>\n"
            << "      <inertia ixx=\"" << num(I(0, 0)) << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\""
            << num(I(0, 2)) << "\" iyy=\"" << num(I(1, 1)) << "\" iyz=\"" << num(I(1, 2))
            << "\" izz=\"" << num(I(2, 2)) << "\"/>\n    </inertial>\n";
      }
      auto points = linkPoints(link);
      for (auto [it, end] = clips.equal_range(link.name); it != end; ++it) {
        const Clip& c = it->second;
        points.erase(std::remove_if(points.begin(), points.end(),
                                    [&](const Eigen::Vector3d& p) { return c.sign * (p[c.axis] - c.value) > 0; }),
                     points.end());
      }
      std::vector<std::vector<Eigen::Vector3d>> parts{points};
      for (auto [it, end] = splits.equal_range(link.name); it != end; ++it) {
        std::vector<std::vector<Eigen::Vector3d>> halves;
        for (const auto& part : parts) {
          std::vector<Eigen::Vector3d> below, above;
          for (const auto& p : part) (p[it->second.first] < it->second.second ? below : above).push_back(p);
          for (auto* half : {&below, &above})
            if (half->size() >= 4) halves.push_back(std::move(*half));
        }
        parts = std::move(halves);
      }
      std::vector<Geometry> pieces;
      const auto sh = shrink.find(link.name);
      for (const auto& part : parts)
        if (part.size() >= 4)
          for (auto& g : fit(part, sh == shrink.end() ? 1.0 : sh->second, boxes.count(link.name) > 0))
            pieces.push_back(g);
      if (!pieces.empty()) {
        const Rgba c = colourOf(link);
        char rgba[96];
        std::snprintf(rgba, sizeof rgba, "%.3f %.3f %.3f %.3f", c[0], c[1], c[2], c[3]);
        for (const char* element : {"visual", "collision"})
          for (const Geometry& raw : pieces) {
            const Geometry g = rounded(raw);
            xml << "    <" << element << ">\n      " << origin(g.X_LG) << "\n      <geometry>"
                << geometryXml(g) << "</geometry>\n";
            if (std::string(element) == "visual")
              xml << "      <material name=\"" << link.name << "\"><color rgba=\"" << rgba << "\"/></material>\n";
            xml << "    </" << element << ">\n";
          }
      }
      xml << "  </link>\n";
    }
    for (const auto& j : d.joints) {
      xml << "  <joint name=\"" << j.name << "\" type=\"" << egotwin::twin::toString(j.type) << "\">\n"
          << "    " << origin(j.X_PJ) << "\n"
          << "    <parent link=\"" << j.parent << "\"/>\n    <child link=\"" << j.child << "\"/>\n";
      if (j.type != JointType::kFixed) {
        xml << "    <axis xyz=\"" << vec(j.axis) << "\"/>\n    <limit";
        if (j.type != JointType::kContinuous) xml << " lower=\"" << num(j.lower) << "\" upper=\"" << num(j.upper) << "\"";
        xml << " effort=\"" << num(j.effort) << "\" velocity=\"" << num(j.velocity) << "\"/>\n";
        if (j.damping != 0 || j.friction != 0)
          xml << "    <dynamics damping=\"" << num(j.damping) << "\" friction=\"" << num(j.friction) << "\"/>\n";
        if (j.mimic)
          xml << "    <mimic joint=\"" << j.mimic->joint << "\" multiplier=\"" << num(j.mimic->multiplier)
              << "\" offset=\"" << num(j.mimic->offset) << "\"/>\n";
      }
      xml << "  </joint>\n";
    }
    xml << "</robot>\n";
    std::ofstream out(output);
    out << xml.str();
    if (!out) throw std::runtime_error("cannot write " + output);
    std::cerr << "wrote " << output << ": " << d.links.size() << " links, " << d.joints.size() << " joints\n";
  } catch (const std::exception& e) {
    std::cerr << "egotwin-derive-model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
