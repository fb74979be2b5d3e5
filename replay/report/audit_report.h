// The collision audit of one or more hand maps over a teleop log: every
// frame's mapped hand pose (kinematic: targets, no physics) checked for
// self-collision per link pair and for joint limits before clamping, and
// the mapping validated against the human hand model.
//
// Ports: in  a Timeline, a RobotModel, hand map names, a WristCalibration;
//        out DIR/report.json (per mapping: share of frames in collision,
//            per-pair counts, depths and runs, worst frames, limit
//            violations per joint, fingertip direction and pinch errors,
//            range use; with repair, the same after it and what it cost),
//            DIR/frames.csv, DIR/audit.png (the mappings side by side over time).
// Called by `egotwin audit` and `egotwin demo`.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "replay/log/timeline.h"
#include "replay/pipeline/replay_engine.h"
#include "retarget/wrist_pose.h"
#include "twin/pose_repair.h"
#include "twin/robot_model.h"
#include "twin/self_collision.h"

namespace egotwin::replay {

// One audited frame of one mapping, as the audit saw it.
struct AuditedFrame {
  const std::string& mapping;
  int mapping_index = 0;                                // in the order given
  const ReplayFrame& frame;                             // its q_target is the audited pose
  const std::vector<twin::LinkPairDistance>& contacts;  // the pairs found overlapping (distance < 0) or touching
  double max_depth = 0;                                 // m
  double limit_excess = 0;                              // rad, before clamping
};

struct AuditOptions {
  int worst_frames = 10;  // listed per mapping
  std::vector<twin::HandSide> sides = {twin::HandSide::kLeft, twin::HandSide::kRight};
  // After each audited frame of each mapping (progress, cancel: it may throw to stop the audit).
  std::function<void()> on_frame;
  // Each audited frame of each mapping with what was found in it (the
  // audit's MCAP output, audit_mcap.h).
  std::function<void(const AuditedFrame&)> on_audited;
  // Set: each frame's mapped pose is also repaired (twin/pose_repair.h), with
  // these settings unless the mapping's file has a repair: block, and
  // each mapping's report gains a `repair` block (after repair: frames in
  // collision, failures, depths, joint change, validation) and audit.png a panel.
  std::optional<twin::PoseRepairOptions> repair;
};

// Audits each mapping (preset name or file) and writes the three outputs
// into `out_dir`; returns report.json's content.
nlohmann::json auditLog(const Timeline& timeline, std::shared_ptr<const twin::RobotModel> model,
                        const std::vector<std::string>& mappings, const retarget::WristCalibration& calibration,
                        const std::string& maps_dir, const std::string& out_dir, const std::string& log_name,
                        const AuditOptions& options = {});

}  // namespace egotwin::replay
