// The compiled robot as one URDF file, for tools that read URDF only
// (PyBullet, MuJoCo's compiler, Pinocchio, coal): a robot config's arm and
// mounted hands become one tree with the same link, joint and coordinate
// names, inertials, limits, mimic tags and geometry.
//
// Ports: in  RobotModel;
//        out URDF XML text. Primitive geometry as <box>, <cylinder> and
//            <sphere>; meshes by their resolved absolute paths with their
//            scale; colours as per-geometry materials.
// Called by `egotwin inspect --write-urdf` and the Python package.
#pragma once

#include <string>

#include "twin/robot_model.h"

namespace egotwin::twin {

// The model's own name becomes the <robot> name. Reading the text back
// (urdf_loader.h) compiles to the same kinematics and geometry.
std::string writeUrdf(const RobotModel& model);

}  // namespace egotwin::twin
