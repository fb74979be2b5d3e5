#include "replay/report/replay_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "twin/atomic_file.h"
#include "retarget/actions.h"

namespace egotwin::replay {
namespace fs = std::filesystem;
using twin::HandSide;

namespace {

void num(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.9g", v);
  s += buf;
}

void pose(std::string& s, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  for (int i = 0; i < 3; ++i) num(s, X.translation()[i]);
  num(s, q.x());
  num(s, q.y());
  num(s, q.z());
  num(s, q.w());
}

// A CSV field: quoted when it holds a comma or a quote.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string s = "\"";
  for (char c : text) s += c == '"' ? std::string("\"\"") : std::string(1, c);
  return s + "\"";
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

const char* const kSides[2] = {"left", "right"};

}  // namespace

ReplayReport::ReplayReport(const Replay& replay, const Timeline& timeline, const std::string& log_name)
    : replay_(replay), timeline_(timeline), log_name_(log_name) {
  const twin::RobotModel& m = replay.model();
  track_max_.assign(m.nq, 0.0);
  track_sq_.assign(m.nq, 0.0);
  trajectory_ = "frame,t,subtask";
  for (int c = 0; c < m.nq; ++c) {
    const std::string& j = m.joint_name[m.q_joint[c]];
    trajectory_ += "," + j + ".target," + j + ".achieved";
  }
  trajectory_ += "\n";
  const RobotJoints& real = timeline.log().robot_state;
  if (!real.empty())
    for (std::size_t r = 0; r < real.names.size(); ++r) {
      int coordinate = -1;
      for (int c = 0; c < m.nq; ++c)
        if (m.joint_name[m.q_joint[c]] == real.names[r]) coordinate = c;
      if (coordinate < 0) real_unmatched_.push_back(real.names[r]);
      else real_.push_back(RealJoint{real.names[r], static_cast<int>(r), coordinate});
    }
  wrists_ = "frame,t";
  actions_ = "frame,t";
  for (int s = 0; s < 2; ++s) {
    const std::string side = kSides[s];
    for (const char* what : {"target", "achieved"})
      for (const char* k : {"x", "y", "z", "qx", "qy", "qz", "qw"}) wrists_ += "," + side + "." + what + "." + k;
    for (const char* k : {"arm_stream", "ik_success", "ik_position_error_m", "ik_orientation_error_rad",
                          "ik_iterations", "held", "rate_limited", "hand_stream", "hand_refused", "clamped"})
      wrists_ += "," + side + "." + k;
    const auto group = m.groups.find(side + "_hand");
    if (group != m.groups.end())
      for (int c : group->second)
        if (!m.isMimic(c)) hand_q_[s].push_back(c);
    if (const retarget::HandMap* map = replay.map(s == 0 ? HandSide::kLeft : HandSide::kRight))
    {
      stats_[s].clamp_count.assign(map->outputs(), 0);
      stats_[s].clamp_excess.assign(map->outputs(), 0.0);
    }
  }
  for (const char* what : {"action", "state"})
    for (int s = 0; s < 2; ++s) {
      const int n = retarget::handActionSize(static_cast<int>(hand_q_[s].size()));
      for (int i = 0; i < n; ++i) actions_ += std::string(",") + what + "." + kSides[s] + "." + std::to_string(i);
    }
  wrists_ += "\n";
  actions_ += "\n";
}

void ReplayReport::add(const ReplayFrame& f) {
  repaired_ += f.repair.changed;
  repair_failed_ += f.repair.failed;
  repair_change_max_ = std::max(repair_change_max_, f.repair.max_joint_change);
  addRealRobot(f);
  const twin::RobotModel& m = replay_.model();
  ++frames_;
  char head[64];
  std::snprintf(head, sizeof head, "%zu,%.9g", f.index, f.t);
  trajectory_ += head;
  trajectory_ += "," + field(f.subtask);
  for (int c = 0; c < m.nq; ++c) {
    num(trajectory_, f.q_target[c]);
    num(trajectory_, f.q_achieved[c]);
    const double e = std::abs(f.q_achieved[c] - f.q_target[c]);
    track_max_[c] = std::max(track_max_[c], e);
    track_sq_[c] += e * e;
  }
  trajectory_ += "\n";

  wrists_ += head;
  actions_ += head;
  for (int s = 0; s < 2; ++s) {
    const SideFrame& sf = f.side[s];
    SideStats& st = stats_[s];
    pose(wrists_, sf.X_HeadWrist_target);
    pose(wrists_, sf.X_HeadWrist_achieved);
    num(wrists_, sf.arm_from_stream);
    num(wrists_, sf.arm_from_stream && sf.ik.ik.success);
    num(wrists_, sf.arm_from_stream ? sf.ik.ik.position_error : 0.0);
    num(wrists_, sf.arm_from_stream ? sf.ik.ik.orientation_error : 0.0);
    num(wrists_, sf.arm_from_stream ? sf.ik.ik.iterations : 0);
    num(wrists_, sf.ik.held);
    num(wrists_, sf.ik.rate_limited);
    num(wrists_, sf.hand_from_stream);
    num(wrists_, sf.hand_refused);
    num(wrists_, sf.clamped);
    if (sf.arm_from_stream) {
      ++st.arm_frames;
      st.ik_success += sf.ik.ik.success;
      st.held += sf.ik.held;
      st.rate_limited += sf.ik.rate_limited;
      st.position_error.push_back(sf.ik.ik.position_error);
      st.orientation_error.push_back(sf.ik.ik.orientation_error);
    }
    st.hand_frames += sf.hand_from_stream;
    st.hand_refused += sf.hand_refused;
    st.clamped_frames += sf.clamped > 0;
  }
  for (int s = 0; s < 2; ++s) {
    const retarget::HandMap* map = replay_.map(s == 0 ? HandSide::kLeft : HandSide::kRight);
    const retarget::HandTargets* t = f.side[s].hand;
    if (!map || !t || !f.side[s].hand_from_stream) continue;
    for (int o = 0; o < map->outputs(); ++o)
      if (t->clamped[o]) {
        ++stats_[s].clamp_count[o];
        stats_[s].clamp_excess[o] = std::max(stats_[s].clamp_excess[o], std::abs(t->unclamped[o] - t->q[o]));
      }
  }
  for (const bool achieved : {false, true}) {
    const Eigen::VectorXd& q = achieved ? f.q_achieved : f.q_target;
    for (int s = 0; s < 2; ++s) {
      Eigen::VectorXd hand(hand_q_[s].size());
      for (std::size_t i = 0; i < hand_q_[s].size(); ++i) hand[i] = q[hand_q_[s][i]];
      const Eigen::VectorXd a = retarget::encodeHandAction(
          achieved ? f.side[s].X_HeadWrist_achieved : f.side[s].X_HeadWrist_target, hand);
      for (int i = 0; i < a.size(); ++i) num(actions_, a[i]);
    }
  }
  wrists_ += "\n";
  actions_ += "\n";
}

void ReplayReport::addRealRobot(const ReplayFrame& f) {
  const std::vector<RobotJointSample>& samples = timeline_.log().robot_state.samples;
  if (real_.empty() || samples.empty() || f.t < samples.front().t || f.t > samples.back().t) return;
  const auto after = std::lower_bound(samples.begin(), samples.end(), f.t,
                                      [](const RobotJointSample& s, double t) { return s.t < t; });
  const auto before = after == samples.begin() ? after : after - 1;
  const double span = after->t - before->t;
  const double a = span > 0 ? (f.t - before->t) / span : 1.0;
  ++real_frames_;
  for (RealJoint& j : real_) {
    const auto r = static_cast<std::size_t>(j.record);
    const double q_real = (1 - a) * before->position[r] + a * after->position[r];
    const double twin = std::abs(f.q_achieved[j.coordinate] - q_real);
    const double target = std::abs(f.q_target[j.coordinate] - q_real);
    j.twin_max = std::max(j.twin_max, twin);
    j.twin_sq += twin * twin;
    j.target_max = std::max(j.target_max, target);
    j.target_sq += target * target;
  }
}

nlohmann::json ReplayReport::summary() const {
  const twin::RobotModel& m = replay_.model();
  nlohmann::json j;
  j["log"] = log_name_;
  j["robot"] = m.name;
  j["frames"] = frames_;
  j["rate_hz"] = timeline_.rate();
  j["duration_s"] = frames_ ? (frames_ - 1) / timeline_.rate() : 0.0;
  for (int s = 0; s < 2; ++s) {
    const SideStats& st = stats_[s];
    const retarget::HandMap* map = replay_.map(s == 0 ? HandSide::kLeft : HandSide::kRight);
    nlohmann::json side;
    side["mapping"] = map ? map->config().name : "";
    side["arm_frames"] = st.arm_frames;
    side["ik_success"] = st.arm_frames ? double(st.ik_success) / st.arm_frames : 0.0;
    side["ik_held_frames"] = st.held;
    side["ik_rate_limited_frames"] = st.rate_limited;
    side["ik_position_error_m"] = {{"median", quantile(st.position_error, 0.5)},
                                   {"max", quantile(st.position_error, 1.0)}};
    side["ik_orientation_error_rad"] = {{"median", quantile(st.orientation_error, 0.5)},
                                        {"max", quantile(st.orientation_error, 1.0)}};
    side["hand_frames"] = st.hand_frames;
    side["hand_refused_frames"] = st.hand_refused;
    side["hand_clamped_frames"] = st.clamped_frames;
    nlohmann::json clamps = nlohmann::json::object();
    if (map)
      for (int o = 0; o < map->outputs(); ++o)
        if (st.clamp_count[o])
          clamps[map->jointName(o)] = {{"frames", st.clamp_count[o]}, {"max_excess_rad", st.clamp_excess[o]}};
    side["clamped_joints"] = clamps;
    j["sides"][kSides[s]] = side;
  }
  nlohmann::json tracking;
  for (const auto& [group, coords] : m.groups) {
    double max = 0, sq = 0;
    for (int c : coords) {
      max = std::max(max, track_max_[c]);
      sq += track_sq_[c];
    }
    const double n = double(coords.size()) * std::max<std::size_t>(frames_, 1);
    tracking[group] = {{"max_rad", max}, {"rms_rad", std::sqrt(sq / n)}};
  }
  j["tracking_error"] = tracking;
  if (!timeline_.log().robot_state.empty()) {
    nlohmann::json joints = nlohmann::json::object();
    const double n = static_cast<double>(std::max<std::size_t>(real_frames_, 1));
    for (const RealJoint& r : real_)
      joints[r.name] = {{"twin_rms", std::sqrt(r.twin_sq / n)},     {"twin_max", r.twin_max},
                        {"target_rms", std::sqrt(r.target_sq / n)}, {"target_max", r.target_max}};
    j["robot_tracking"] = {{"frames", real_frames_},
                           {"units", "rad (revolute), m (prismatic)"},
                           {"joints", joints},
                           {"joints_not_in_the_model", real_unmatched_}};
  }
  if (replay_.options().repair)
    j["repair"] = {{"frames_repaired", repaired_},
                   {"frames_failed", repair_failed_},
                   {"max_joint_change_rad", repair_change_max_}};
  nlohmann::json streams;
  for (const StreamReport& r : timeline_.reports()) {
    if (!r.present) continue;
    nlohmann::json gaps = nlohmann::json::array();
    for (const TimeGap& g : r.gaps) gaps.push_back({g.start, g.end});
    streams[toString(r.stream)] = {{"samples", r.samples},         {"rate_hz", r.rate_hz},
                                   {"gaps", gaps},                 {"duplicates", r.duplicates},
                                   {"out_of_order", r.out_of_order}, {"jumps", r.jumps.size()},
                                   {"frames_in_gaps", r.frames_in_gaps}};
  }
  j["streams"] = streams;
  return j;
}

void ReplayReport::write(const std::string& dir) const {
  fs::create_directories(dir);
  twin::writeFileAtomically((fs::path(dir) / "trajectory.csv").string(), trajectory_);
  twin::writeFileAtomically((fs::path(dir) / "wrists.csv").string(), wrists_);
  twin::writeFileAtomically((fs::path(dir) / "actions.csv").string(), actions_);
  // The summary last: its presence says the run is whole.
  twin::writeFileAtomically((fs::path(dir) / "summary.json").string(), summary().dump(2) + "\n");
}

}  // namespace egotwin::replay
