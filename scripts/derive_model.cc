// egotwin-derive-model: writes one of the project's embedded models from a
// vendor URDF. The kinematics and inertia are the vendor's figures, carried
// over number by number (joint origins, axes, limits, mimic, masses); the
// geometry is derived by the project's own code: each collision mesh as its
// convex decomposition, every piece's hull cut down to a vertex budget and
// written as its own OBJ (one convex <collision> each, as any URDF reader
// takes a mesh), and each visual mesh simplified to a triangle budget, one
// OBJ per material with its colour. docs/models.md says how and why.
//
//   egotwin-derive-model VENDOR.urdf --out OUT.urdf [--meshes SUBDIR]
//       [--drop LINK]... [--model-path DIR]... [--cite TEXT]
//       [--max-pieces N] [--tolerance M] [--hull-vertices N] [--visual-triangles N]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "scripts/derived_geometry.h"
#include "twin/decomposition_cache.h"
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

std::string primitiveXml(const Geometry& g) {
  switch (g.kind) {
    case GeometryKind::kBox: return "<box size=\"" + vec(g.size) + "\"/>";
    case GeometryKind::kCylinder:
      return "<cylinder radius=\"" + num(g.size.x()) + "\" length=\"" + num(g.size.z()) + "\"/>";
    case GeometryKind::kSphere: return "<sphere radius=\"" + num(g.size.x()) + "\"/>";
    case GeometryKind::kMesh: break;
  }
  throw std::logic_error("a mesh is written as its own file");
}

std::string rgbaXml(const Rgba& c) {
  char rgba[96];
  std::snprintf(rgba, sizeof rgba, "%.3f %.3f %.3f %.3f", c[0], c[1], c[2], c[3]);
  return rgba;
}

// What a derivation made, for the summary line and docs/models.md.
struct Tally {
  int pieces = 0, max_piece_vertices = 0;
  double max_decomposition_deviation = 0, max_simplification_error = 0;
  std::size_t visual_triangles = 0, vendor_visual_triangles = 0;
};

// Writes a link's geometry: the URDF elements into xml, the meshes as OBJ
// files under dir (named after the link, referenced as subdir/...).
class GeometryWriter {
 public:
  GeometryWriter(std::filesystem::path dir, std::string subdir, egotwin::derive::PieceOptions pieces,
                 std::size_t visual_triangles)
      : dir_(std::move(dir)), subdir_(std::move(subdir)), pieces_(std::move(pieces)),
        visual_triangles_(visual_triangles) {}

  void link(const LinkDesc& link, std::ostream& xml) {
    int file = 0;
    for (const Geometry& g : link.visuals) {
      if (g.kind != GeometryKind::kMesh) {
        element(xml, "visual", g.X_LG, primitiveXml(g), g.color.value_or(colourOf(link)), link.name + "_v" + std::to_string(file++));
        continue;
      }
      if (!g.mesh) continue;
      tally.vendor_visual_triangles += g.mesh->triangleCount();
      const auto simple = egotwin::derive::visualMesh(g.mesh, visual_triangles_);
      for (const auto& part : simple->parts) {
        egotwin::derive::ObjObject o{"visual"};
        for (const auto& p : part.vertices) o.vertices.push_back(p.cast<double>());
        for (std::size_t k = 0; k + 2 < part.indices.size(); k += 3)
          o.triangles.push_back({int(part.indices[k]), int(part.indices[k + 1]), int(part.indices[k + 2])});
        const std::string name = link.name + "_v" + std::to_string(file++);
        egotwin::derive::writeObj((dir_ / (name + ".obj")).string(), {o});
        tally.visual_triangles += o.triangles.size();
        element(xml, "visual", g.X_LG, meshXml(name + ".obj"),
                g.color ? *g.color : part.color.value_or(colourOf(link)), name);
      }
    }
    file = 0;
    for (const Geometry& g : link.collisions) {
      if (g.kind != GeometryKind::kMesh) {
        element(xml, "collision", g.X_LG, primitiveXml(g), std::nullopt, "");
        continue;
      }
      if (!g.mesh) continue;
      std::vector<egotwin::derive::ObjObject> objects;
      egotwin::derive::PieceOptions options = pieces_;
      if (const auto it = link_pieces.find(link.name); it != link_pieces.end())
        options.decomposition.max_pieces = it->second;
      auto derived = egotwin::derive::collisionPieces(*g.mesh, options);
      for (auto [it, end] = drop_pieces.equal_range(link.name); it != end; ++it) {
        const DropPieces& drop = it->second;
        derived.erase(std::remove_if(derived.begin(), derived.end(),
                                     [&](const egotwin::derive::DerivedPiece& p) {
                                       for (const auto& v : p.vertices)
                                         if (drop.sign * ((g.X_LG * v)[drop.axis] - drop.value) > 0) return false;
                                       return true;
                                     }),
                      derived.end());
      }
      for (const auto& piece : derived) {
        objects.push_back({"piece" + std::to_string(objects.size()), piece.vertices, piece.triangles});
        ++tally.pieces;
        tally.max_piece_vertices = std::max<int>(tally.max_piece_vertices, piece.vertices.size());
        tally.max_decomposition_deviation = std::max(tally.max_decomposition_deviation, piece.decomposition_deviation);
        tally.max_simplification_error = std::max(tally.max_simplification_error, piece.simplification_error);
      }
      if (objects.empty()) continue;
      if (verbose) {
        double dev = 0, err = 0;
        for (const auto& piece : derived) dev = std::max(dev, piece.decomposition_deviation), err = std::max(err, piece.simplification_error);
        std::fprintf(stderr, "  %s: %zu pieces, decomposition within %.3f mm, simplification within %.3f mm\n",
                     link.name.c_str(), derived.size(), dev * 1e3, err * 1e3);
      }
      const std::string name = link.name + "_c" + std::to_string(file++) + ".obj";
      egotwin::derive::writeObj((dir_ / name).string(), objects);
      element(xml, "collision", g.X_LG, meshXml(name), std::nullopt, "");
    }
  }

  Tally tally;
  bool verbose = false;
  std::map<std::string, int> link_pieces;  // --pieces LINK=N
  // --drop-pieces LINK:AXIS<VALUE (sign 1) or AXIS>VALUE (sign -1): pieces
  // wholly on that side (link frame) are left out.
  struct DropPieces {
    int axis;
    double sign, value;
  };
  std::multimap<std::string, DropPieces> drop_pieces;

 private:
  std::string meshXml(const std::string& name) const {
    return "<mesh filename=\"" + subdir_ + "/" + name + "\"/>";
  }
  static void element(std::ostream& xml, const char* kind, const Eigen::Isometry3d& X, const std::string& geometry,
                      const std::optional<Rgba>& colour, const std::string& material) {
    xml << "    <" << kind << ">\n      " << origin(X) << "\n      <geometry>" << geometry << "</geometry>\n";
    if (colour) xml << "      <material name=\"" << material << "\"><color rgba=\"" << rgbaXml(*colour) << "\"/></material>\n";
    xml << "    </" << kind << ">\n";
  }

  std::filesystem::path dir_;
  std::string subdir_;
  egotwin::derive::PieceOptions pieces_;
  std::size_t visual_triangles_;
};

void writeInertial(const egotwin::twin::Inertial& in, std::ostream& xml) {
  const Eigen::Matrix3d& I = in.inertia;
  xml << "    <inertial>\n      " << origin(in.X_LCom) << "\n"
      << "      <mass value=\"" << num(in.mass) << "\"/>\n"
      << "      <inertia ixx=\"" << num(I(0, 0)) << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\"" << num(I(0, 2))
      << "\" iyy=\"" << num(I(1, 1)) << "\" iyz=\"" << num(I(1, 2)) << "\" izz=\"" << num(I(2, 2))
      << "\"/>\n    </inertial>\n";
}

void writeJoint(const egotwin::twin::JointDesc& j, std::ostream& xml) {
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes an embedded egotwin model from a vendor URDF: the vendor's kinematics and inertia, "
               "geometry derived from its meshes (convex pieces for collision, simplified visuals)."};
  std::string input, output, cite, subdir = "meshes";
  std::vector<std::string> drop, model_path;
  egotwin::derive::PieceOptions pieces;
  pieces.cache_dir = egotwin::twin::defaultDecompositionCacheDir();
  std::size_t visual_triangles = 2000;
  app.add_option("urdf", input, "vendor URDF")->required()->check(CLI::ExistingFile);
  app.add_option("--out", output, "URDF to write")->required();
  app.add_option("--meshes", subdir, "folder beside the URDF the OBJ files go to (default: meshes)");
  app.add_option("--drop", drop, "remove this link and everything below it");
  app.add_option("--model-path", model_path, "folders searched for package:// meshes");
  app.add_option("--cite", cite, "where the vendor figures come from, for the file's header");
  app.add_option("--max-pieces", pieces.decomposition.max_pieces, "convex pieces per collision mesh (default: 16)")
      ->check(CLI::Range(1, 256));
  app.add_option("--tolerance", pieces.decomposition.tolerance,
                 "m: pieces are split while their hulls stand off the mesh by more (default: 0.0002)")
      ->check(CLI::PositiveNumber);
  app.add_option("--merge-tolerance", pieces.merge_tolerance,
                 "m: neighbouring pieces are merged while their hull stands off them by at most this (default: 0.0003)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-merged", pieces.max_merged, "pieces per collision mesh after merging, at most (default: no cap)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--hull-vertices", pieces.max_vertices, "vertices per convex piece, at most (default: 32)")
      ->check(CLI::Range(4, 1000));
  app.add_option("--visual-triangles", visual_triangles, "triangles per visual mesh, at most (default: 2000)")
      ->check(CLI::Range(4, 1000000));
  std::vector<std::string> piece_args, drop_piece_args;
  app.add_option("--drop-pieces", drop_piece_args,
                 "LINK:AXIS<VALUE or LINK:AXIS>VALUE (AXIS x, y or z of the link frame, VALUE in m): leave out "
                 "that link's pieces lying wholly on that side (a root inside its parent)");
  app.add_option("--pieces", piece_args, "LINK=N: that link's meshes get N convex pieces each, not --max-pieces");
  bool verbose = false;
  app.add_flag("--verbose", verbose, "one line per link's collision mesh: pieces and how far they stand off");
  CLI11_PARSE(app, argc, argv);
  try {
    egotwin::twin::UrdfOptions options;
    options.model_path = egotwin::twin::ModelPath::fromEnvironment(model_path);
    egotwin::twin::RobotDescription d = egotwin::twin::loadUrdf(input, options);
    for (const auto& link : drop) d.removeSubtree(link);
    const std::filesystem::path dir = std::filesystem::absolute(output).parent_path() / subdir;
    std::filesystem::create_directories(dir);
    GeometryWriter geometry(dir, subdir, pieces, visual_triangles);
    geometry.verbose = verbose;
    for (const auto& arg : drop_piece_args) {
      const auto colon = arg.find(':');
      if (colon == std::string::npos || arg.size() < colon + 4 || std::string("xyz").find(arg[colon + 1]) == std::string::npos ||
          (arg[colon + 2] != '<' && arg[colon + 2] != '>'))
        throw std::runtime_error("--drop-pieces wants LINK:AXIS<VALUE or LINK:AXIS>VALUE, got " + arg);
      const std::string link = arg.substr(0, colon);
      if (!d.findLink(link)) throw std::runtime_error("--drop-pieces: no link '" + link + "'");
      geometry.drop_pieces.emplace(link, GeometryWriter::DropPieces{int(std::string("xyz").find(arg[colon + 1])),
                                                                    arg[colon + 2] == '<' ? 1.0 : -1.0,
                                                                    std::stod(arg.substr(colon + 3))});
    }
    for (const auto& arg : piece_args) {
      const auto eq = arg.find('=');
      const std::string link = arg.substr(0, eq);
      const int n = eq == std::string::npos ? 0 : std::atoi(arg.c_str() + eq + 1);
      if (n < 1) throw std::runtime_error("--pieces wants LINK=N with N >= 1, got " + arg);
      if (!d.findLink(link)) throw std::runtime_error("--pieces: no link '" + link + "'");
      geometry.link_pieces[link] = n;
    }

    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n"
        << "<!-- egotwin embedded model, written by egotwin-derive-model (docs/models.md).\n"
        << "     Joint origins, axes, limits, mimic terms and inertials are the vendor's\n"
        << "     figures" << (cite.empty() ? "" : ", from " + cite) << ".\n"
        << "     Geometry is derived from the vendor's meshes by egotwin's own code: each\n"
        << "     collision mesh as convex pieces (at most " << pieces.decomposition.max_pieces << " per mesh, "
        << pieces.max_vertices << " vertices each),\n"
        << "     each visual mesh simplified to at most " << visual_triangles << " triangles. -->\n"
        << "<robot name=\"" << d.name << "\">\n";
    for (const LinkDesc& link : d.links) {
      xml << "  <link name=\"" << link.name << "\">\n";
      if (link.inertial.present) writeInertial(link.inertial, xml);
      geometry.link(link, xml);
      xml << "  </link>\n";
    }
    for (const auto& j : d.joints) writeJoint(j, xml);
    xml << "</robot>\n";
    std::ofstream out(output);
    out << xml.str();
    out.close();
    if (!out) throw std::runtime_error("cannot write " + output);
    const Tally& t = geometry.tally;
    std::fprintf(stderr,
                 "wrote %s: %zu links, %zu joints; %d convex pieces (at most %d vertices; decomposition within "
                 "%.3f mm, simplification within %.3f mm); visuals %zu triangles of the vendor's %zu\n",
                 output.c_str(), d.links.size(), d.joints.size(), t.pieces, t.max_piece_vertices,
                 t.max_decomposition_deviation * 1e3, t.max_simplification_error * 1e3, t.visual_triangles,
                 t.vendor_visual_triangles);
  } catch (const std::exception& e) {
    std::cerr << "egotwin-derive-model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
