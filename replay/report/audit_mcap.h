// An audit as an MCAP file Foxglove opens with no plugins (docs/foxglove.md):
// the robot as the replay's MCAP draws it (/robot_description, /tf,
// /joint_targets), posed in the first mapping's audited targets, and per
// mapping
//   /audit/<mapping>/contacts  foxglove.SceneUpdate: a red sphere at each
//                              overlapping pair's contact (between its two
//                              nearest points), its diameter the depth
//                              (at least 2 mm), in the root link's frame
//   /audit/<mapping>/figures   egotwin.AuditFigures: the frame's contacts,
//                              deepest penetration (m) and largest
//                              limit excess (rad), for the Plot panel
// per audited frame, at the log's times. Mappings are audited one after
// another, so the file holds each mapping's run in turn (messages are not
// in time order across mappings; Foxglove and the mcap reader sort them).
//
// Ports: in  the robot model, the audit's frames (AuditOptions::on_audited);
//        out one .mcap file.
// Called by `egotwin audit --mcap`.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "replay/report/audit_report.h"
#include "replay/report/replay_mcap.h"

namespace egotwin::replay {

class AuditMcap {
 public:
  AuditMcap(const std::string& path, std::shared_ptr<const twin::RobotModel> model);
  void add(const AuditedFrame& frame);
  void close();

 private:
  std::shared_ptr<const twin::RobotModel> model_;
  ReplayMcap mcap_;
  struct Channels {
    std::uint16_t contacts = 0, figures = 0;
  };
  std::map<std::string, Channels> channels_;  // by mapping
  std::string buffer_;
};

}  // namespace egotwin::replay
