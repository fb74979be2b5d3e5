// URDF files into a RobotDescription, with urdfdom.
//
// Ports: in  a URDF path (or text), a ModelPath for package:// meshes;
//        out RobotDescription with meshes loaded through assimp;
//        throws ModelError naming the file, the element (with its line) and
//        what was expected.
// Called by the robot config loader and `egotwin inspect --urdf`.
#pragma once

#include <string>

#include "twin/mesh.h"
#include "twin/model_path.h"
#include "twin/robot_description.h"

namespace egotwin::twin {

struct UrdfOptions {
  ModelPath model_path;
  // Load a link whose mesh file is missing without that geometry, and warn.
  bool allow_missing_meshes = false;
  MeshCache* mesh_cache = nullptr;  // shared across loads when set
};

RobotDescription loadUrdf(const std::string& path, const UrdfOptions& options);
// `path` names the file in messages and anchors relative mesh paths.
RobotDescription parseUrdf(const std::string& xml, const std::string& path,
                           const UrdfOptions& options);

}  // namespace egotwin::twin
