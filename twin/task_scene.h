// Task scenes: the table and the objects a task is done on, read from a
// YAML file a person can write (docs/scenes.md).
//
// Ports: in  a scene file (objects as primitives, meshes or several of
//            them, each with a pose, size and colour), a MeshCache;
//        out TaskScene: per object its pose in the world (the robot's
//            root link frame) and its parts as twin::Geometry.
// Called by the renderer's scene builder and the CLI (--scene NAME).
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "twin/robot_description.h"

namespace egotwin::twin {

struct SceneObject {
  std::string name;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // object in the world
  // The object's shapes; each part's X_LG is its pose in the object frame
  // and each has a colour (the part's, else the object's, else grey).
  std::vector<Geometry> parts;
  int line = 0;  // where the file declares it
};

struct TaskScene {
  std::string name;
  std::string description;
  std::string source;  // the file it was read from
  std::vector<SceneObject> objects;

  const SceneObject* find(const std::string& name) const;
  std::size_t triangleCount() const;  // of the mesh parts
};

// Reads a scene file; mesh paths are relative to the file's folder. Throws
// ModelError naming the file, line and field for anything it does not
// expect (unknown keys, a part with no shape or two, sizes that are not
// positive, colours outside [0, 1], duplicate object names, missing meshes).
TaskScene loadTaskScene(const std::string& path, MeshCache& meshes);
TaskScene loadTaskScene(const std::string& path);

// The shipped scenes' names, from the .yaml files in a scenes folder, sorted.
std::vector<std::string> sceneNames(const std::string& scenes_dir);

}  // namespace egotwin::twin
