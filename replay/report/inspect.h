// What `egotwin inspect` reports about a compiled robot.
//
// Ports: in  RobotModel; out a JSON report and its text rendering.
// Called by `egotwin inspect` and `egotwin demo`; the pairs by `inspect --json`.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <string>

#include "twin/robot_model.h"

namespace egotwin::replay {

nlohmann::json inspectReport(const twin::RobotModel& model);
// The link pairs that may collide, by link name: `self_contact_pairs` (the
// Bullet world's hand self-contact, twin/bullet_world.h) and `audit_pairs`
// (the collision audit's, with their kind, less the allowed pairs).
nlohmann::json collisionPairsReport(std::shared_ptr<const twin::RobotModel> model);
std::string inspectText(const nlohmann::json& report);

}  // namespace egotwin::replay
