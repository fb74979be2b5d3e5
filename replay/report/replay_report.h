// What a replay writes: per-frame CSVs and a summary, gathered frame by
// frame and written when the run is whole (every file under a temporary
// name first, so a failed run leaves nothing that looks finished).
//
// Ports: in  ReplayFrames from Replay::run, the Timeline's stream reports;
//        out DIR/trajectory.csv (targets and achieved q per coordinate),
//            DIR/wrists.csv (wrist poses, IK residuals, stream use, clamps),
//            DIR/actions.csv (commanded and achieved {p, r6d, q} per hand, head frame),
//            DIR/summary.json (with `robot_tracking` where the log holds the
//            real robot's joints: the twin and the targets against them).
// Numbers are printed with 9 significant digits: the same replay gives the
// same bytes.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "replay/pipeline/replay_engine.h"

namespace egotwin::replay {

class ReplayReport {
 public:
  ReplayReport(const Replay& replay, const Timeline& timeline, const std::string& log_name);
  void add(const ReplayFrame& frame);
  nlohmann::json summary() const;
  // Writes the four files into `dir` (created if missing).
  void write(const std::string& dir) const;

 private:
  struct SideStats {
    std::size_t arm_frames = 0, ik_success = 0, held = 0, rate_limited = 0;
    std::vector<double> position_error, orientation_error;  // m, rad: per arm frame
    std::size_t hand_frames = 0, hand_refused = 0, clamped_frames = 0;
    std::vector<std::size_t> clamp_count;  // per map output: frames clamped
    std::vector<double> clamp_excess;      // per map output: the largest excess over the limit, rad
  };
  const Replay& replay_;
  const Timeline& timeline_;
  std::string log_name_;
  std::vector<int> hand_q_[2];  // independent hand coordinates per side
  std::string trajectory_, wrists_, actions_;
  SideStats stats_[2];
  std::vector<double> track_max_, track_sq_;  // per coordinate
  std::size_t frames_ = 0;
  // The real robot's record (TeleopLog::robot_state), per joint it shares
  // with the model: |achieved - real| and |target - real| at each frame
  // within the record's span, the record interpolated linearly.
  struct RealJoint {
    std::string name;
    int record = -1, coordinate = -1;  // index in the record, in q
    double twin_max = 0, twin_sq = 0, target_max = 0, target_sq = 0;
  };
  void addRealRobot(const ReplayFrame& f);
  std::vector<RealJoint> real_;
  std::vector<std::string> real_unmatched_;  // recorded joints the model does not have
  std::size_t real_frames_ = 0;
  std::size_t repaired_ = 0, repair_failed_ = 0;  // with repair on
  double repair_change_max_ = 0;                  // rad
};

}  // namespace egotwin::replay
