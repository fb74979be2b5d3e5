#include "replay/report/audit_report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "replay/report/chart.h"
#include "twin/atomic_file.h"
#include "replay/pipeline/replay_engine.h"
#include "retarget/fingertip_retarget.h"
#include "retarget/keypoint_angles.h"
#include "twin/collision_audit.h"
#include "twin/kinematics.h"

namespace egotwin::replay {
namespace fs = std::filesystem;
using twin::HandSide;

namespace {

const char* const kFingers[5] = {"thumb", "index", "middle", "ring", "little"};

struct PairStats {
  std::size_t frames = 0;
  double max_depth = 0;  // m, positive
  std::size_t run = 0, longest_run = 0;
  std::size_t worst_frame = 0;
  std::size_t last_frame = 0;
};

struct LimitStats {
  std::size_t frames = 0;
  double max_excess = 0;  // rad
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

nlohmann::json spread(const std::vector<double>& v) {
  return {{"median", quantile(v, 0.5)}, {"p95", quantile(v, 0.95)}, {"max", quantile(v, 1.0)}};
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// What every mapping's audit shares: the robot, its collision audit, the
// human hand model and the fingertip retargeters that validate against it.
struct AuditContext {
  const Timeline& timeline;
  std::shared_ptr<const twin::RobotModel> model;
  const twin::CollisionAudit& audit;
  twin::HumanHandModel human;
  std::array<std::unique_ptr<retarget::FingertipRetargeter>, 2> tips;
  const AuditOptions& options;
};

// One mapping's audit, frame by frame: collisions per pair, limit excesses
// before clamping, the range the targets use, the fingertip validation,
// frames.csv's rows and the chart's series.
class MappingAudit {
 public:
  MappingAudit(const AuditContext& c, const std::string& name, std::array<std::shared_ptr<const retarget::HandMap>, 2> maps,
               int index)
      : c_(c), name_(name), maps_(std::move(maps)), index_(index), data_(*c.model),
        depth_series_{name, chartColour(index), {}}, limit_series_{name, chartColour(index), {}},
        repaired_series_{name, chartColour(index), {}} {
    // The map's own repair: block where it has one (both hands share the file).
    if (c.options.repair) {
      const auto& own = (maps_[0] ? maps_[0] : maps_[1])->config().repair;
      repair_ = std::make_unique<twin::PoseRepair>(c.audit, own ? *own : *c.options.repair);
    }
  }

  void frame(const ReplayFrame& f, std::string& csv) {
    std::string pair_list;
    const double max_depth = collisions(f, pair_list);
    const double excess = limits(f);
    double dir_mean = 0, pinch_mean = 0;
    const bool validated = validate(f, f.q_target, dir_mean, pinch_mean, before_);
    depth_series_.y.push_back(max_depth);
    limit_series_.y.push_back(excess);
    if (c_.options.on_audited) c_.options.on_audited(AuditedFrame{name_, index_, f, close_, max_depth, excess});
    csv += std::to_string(f.index) + "," + fmt(f.t) + "," + name_ + "," + std::to_string(close_.size()) + "," +
           fmt(max_depth) + "," + fmt(excess) + "," + (validated ? fmt(dir_mean) : "") + "," +
           (pinch_n_ ? fmt(pinch_mean) : "") + "," + pair_list;
    if (repair_) {
      const auto [depth, change] = repaired(f);
      csv += "," + fmt(depth) + "," + fmt(change);
    }
    csv += "\n";
  }

  nlohmann::json summary() const;
  ChartSeries& depthSeries() { return depth_series_; }
  ChartSeries& limitSeries() { return limit_series_; }
  ChartSeries& repairedSeries() { return repaired_series_; }

 private:
  // The fingertip validation's figures, before or after repair.
  struct Validation {
    std::array<std::vector<double>, 5> direction_error;  // deg, per finger
    std::array<std::vector<double>, 4> pinch_error;      // mm, thumb to each finger
  };
  double collisions(const ReplayFrame& f, std::string& pair_list);
  double limits(const ReplayFrame& f);
  bool validate(const ReplayFrame& f, const Eigen::VectorXd& q, double& dir_mean, double& pinch_mean, Validation& v);
  // The frame's pose repaired: its deepest overlap left (m) and largest joint change (rad).
  std::pair<double, double> repaired(const ReplayFrame& f);
  nlohmann::json validationJson(const Validation& v) const;
  nlohmann::json repairSummary() const;

  const AuditContext& c_;
  std::string name_;
  std::array<std::shared_ptr<const retarget::HandMap>, 2> maps_;
  int index_;
  twin::KinematicsData data_;
  twin::CollisionCache cache_;
  std::vector<twin::LinkPairDistance> close_;
  std::map<std::pair<int, int>, PairStats> pairs_;
  std::map<std::string, LimitStats> limits_;
  std::map<std::string, std::pair<double, double>> range_;  // joint -> (min, max) of the targets
  Validation before_, after_;
  std::vector<std::pair<double, std::size_t>> worst_;       // (depth, frame)
  std::size_t in_collision_ = 0;
  std::map<std::string, std::size_t> by_kind_;
  int pinch_n_ = 0;  // this frame's pinch distances
  TimelineFrame tf_;
  ChartSeries depth_series_, limit_series_, repaired_series_;
  // Repair: the repairer, the last repaired pose, and what repair did.
  std::unique_ptr<twin::PoseRepair> repair_;
  Eigen::VectorXd repaired_q_, previous_q_;
  bool have_previous_ = false;
  std::size_t repaired_frames_ = 0, failed_frames_ = 0, collision_after_ = 0, limit_after_ = 0;
  std::vector<double> joint_change_, depth_after_;  // per frame: rad, m
  double repair_seconds_ = 0;
};


// The frame's overlapping pairs; returns the deepest penetration (m).
double MappingAudit::collisions(const ReplayFrame& f, std::string& pair_list) {
  const twin::RobotModel& m = *c_.model;
  twin::forwardKinematics(m, f.q_target, data_);
  c_.audit.check(data_, 0.0, close_, &cache_);
  double max_depth = 0;
  std::map<std::string, bool> kinds_here;
  for (const auto& d : close_) {
    if (d.distance >= 0) continue;
    PairStats& ps = pairs_[{d.link_a, d.link_b}];
    ps.run = (ps.frames > 0 && ps.last_frame + 1 == f.index) ? ps.run + 1 : 1;
    ps.longest_run = std::max(ps.longest_run, ps.run);
    ps.last_frame = f.index;
    ++ps.frames;
    if (-d.distance > ps.max_depth) ps.max_depth = -d.distance, ps.worst_frame = f.index;
    max_depth = std::max(max_depth, -d.distance);
    kinds_here[twin::toString(c_.audit.kind(d.link_a, d.link_b))] = true;
    pair_list += (pair_list.empty() ? "" : ";") + m.link_name[d.link_a] + "/" + m.link_name[d.link_b];
  }
  for (const auto& [k, _] : kinds_here) ++by_kind_[k];
  if (max_depth > 0) {
    ++in_collision_;
    worst_.emplace_back(max_depth, f.index);
  }
  return max_depth;
}

// Limits before clamping, and the range the targets use; returns the
// frame's largest excess (rad).
double MappingAudit::limits(const ReplayFrame& f) {
  double excess = 0;
  for (HandSide side : c_.options.sides) {
    const int s = TeleopLog::index(side);
    const retarget::HandMap* map = maps_[s].get();
    const retarget::HandTargets* t = f.side[s].hand;
    if (!map || !t) continue;
    for (int o = 0; o < map->outputs(); ++o) {
      auto& r = range_.try_emplace(map->jointName(o), INFINITY, -INFINITY).first->second;
      r.first = std::min(r.first, t->q[o]);
      r.second = std::max(r.second, t->q[o]);
      if (!f.side[s].hand_from_stream || !t->clamped[o]) continue;
      const double e = std::abs(t->unclamped[o] - t->q[o]);
      LimitStats& ls = limits_[map->jointName(o)];
      ++ls.frames;
      ls.max_excess = std::max(ls.max_excess, e);
      excess = std::max(excess, e);
    }
  }
  return excess;
}

// Validation against the human hand model driven by the same glove or
// keypoints: the fingertip directions and pinch distances, robot against
// human, in the palm frame. False when no side was validated.
bool MappingAudit::validate(const ReplayFrame& f, const Eigen::VectorXd& q, double& dir_mean, double& pinch_mean,
                            Validation& v) {
  c_.timeline.frame(f.index, tf_);
  double dir_sum = 0, pinch_sum = 0;
  int dir_n = 0;
  pinch_n_ = 0;
  for (HandSide side : c_.options.sides) {
    const int s = TeleopLog::index(side);
    if (!c_.tips[s] || !f.side[s].hand_from_stream) continue;
    twin::HandAngles angles{};
    if (tf_.isValid(gloveStream(side))) {
      angles = twin::manusToAnatomical(tf_.glove[s], side);
    } else {
      const retarget::KeypointAngles ka = retarget::keypointsToHandAngles(tf_.keypoints[s], side);
      if (!ka.ok) continue;
      angles = ka.angles;
    }
    const twin::HandKeypoints k = twin::humanHandKeypoints(c_.human, angles, side);
    const retarget::FingertipRetargeter& ft = *c_.tips[s];
    Eigen::VectorXd x(ft.dof());
    ft.extract(q, x);
    retarget::TipPositions robot;
    ft.kinematics().forward(x, robot);
    retarget::TipPositions target;
    ft.targets(k, target);  // scaled human tips in the palm frame
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector3d a = target.col(j), b = robot.col(j);
      const double cosine = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
      const double deg = std::acos(cosine) * 180 / M_PI;
      v.direction_error[j].push_back(deg);
      dir_sum += deg;
      ++dir_n;
    }
    for (int j = 1; j < 5; ++j) {
      const double e = 1000 * std::abs((target.col(0) - target.col(j)).norm() - (robot.col(0) - robot.col(j)).norm());
      v.pinch_error[j - 1].push_back(e);
      pinch_sum += e;
      ++pinch_n_;
    }
  }
  if (dir_n) dir_mean = dir_sum / dir_n;
  if (pinch_n_) pinch_mean = pinch_sum / pinch_n_;
  return dir_n > 0;
}

nlohmann::json MappingAudit::summary() const {
  const twin::RobotModel& m = *c_.model;
  nlohmann::json mj;
  const std::size_t frames = c_.timeline.frameCount();
  mj["frames"] = frames;
  mj["frames_in_collision"] = in_collision_;
  mj["share_in_collision"] = frames ? double(in_collision_) / frames : 0.0;
  mj["frames_by_kind"] = by_kind_;
  std::vector<std::pair<std::pair<int, int>, PairStats>> sorted(pairs_.begin(), pairs_.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second.frames > b.second.frames; });
  nlohmann::json pj = nlohmann::json::array();
  for (const auto& [key, ps] : sorted)
    pj.push_back({{"a", m.link_name[key.first]},
                  {"b", m.link_name[key.second]},
                  {"kind", twin::toString(c_.audit.kind(key.first, key.second))},
                  {"frames", ps.frames},
                  {"max_depth_m", ps.max_depth},
                  {"longest_run_frames", ps.longest_run},
                  {"worst_frame", ps.worst_frame}});
  mj["pairs"] = pj;
  auto worst = worst_;
  std::stable_sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  nlohmann::json wj = nlohmann::json::array();
  for (std::size_t i = 0; i < worst.size() && static_cast<int>(i) < c_.options.worst_frames; ++i)
    wj.push_back({{"frame", worst[i].second}, {"t", c_.timeline.frameTime(worst[i].second)}, {"max_depth_m", worst[i].first}});
  mj["worst_frames"] = wj;
  nlohmann::json lj = nlohmann::json::object();
  for (const auto& [joint, ls] : limits_) lj[joint] = {{"frames", ls.frames}, {"max_excess_rad", ls.max_excess}};
  mj["limit_violations"] = lj;
  nlohmann::json vj = validationJson(before_);
  nlohmann::json ru = nlohmann::json::object();
  for (const auto& [joint, r] : range_) {
    const int q = m.qIndex(joint);
    const double span = m.q_upper[q] - m.q_lower[q];
    ru[joint] = span > 0 && std::isfinite(span) ? (r.second - r.first) / span : 0.0;
  }
  vj["range_use"] = ru;
  mj["validation"] = vj;
  if (repair_) mj["repair"] = repairSummary();
  return mj;
}

nlohmann::json MappingAudit::validationJson(const Validation& v) const {
  nlohmann::json vj;
  for (int j = 0; j < 5; ++j) vj["fingertip_direction_error_deg"][kFingers[j]] = spread(v.direction_error[j]);
  for (int j = 1; j < 5; ++j) vj["pinch_distance_error_mm"][std::string("thumb_") + kFingers[j]] = spread(v.pinch_error[j - 1]);
  return vj;
}

// Each frame's mapped pose repaired, with the pull toward the last repaired
// frame; the repaired pose audited as the mapped one is.
std::pair<double, double> MappingAudit::repaired(const ReplayFrame& f) {
  repaired_q_ = f.q_target;
  const auto start = std::chrono::steady_clock::now();
  const twin::PoseRepairResult r = repair_->repair(repaired_q_, have_previous_ ? &previous_q_ : nullptr);
  repair_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  previous_q_ = repaired_q_;
  have_previous_ = true;
  repaired_frames_ += r.changed;
  failed_frames_ += r.failed;
  if (r.deepest_after > repair_->options().allowed_depth) ++collision_after_;
  const twin::RobotModel& m = *c_.model;
  for (int c = 0; c < m.nq; ++c)
    if (repaired_q_[c] < m.q_lower[c] - 1e-12 || repaired_q_[c] > m.q_upper[c] + 1e-12) {
      ++limit_after_;
      break;
    }
  joint_change_.push_back(r.max_joint_change);
  depth_after_.push_back(r.deepest_after);
  repaired_series_.y.push_back(r.deepest_after);
  double dir_mean = 0, pinch_mean = 0;
  validate(f, repaired_q_, dir_mean, pinch_mean, after_);
  return {r.deepest_after, r.max_joint_change};
}

nlohmann::json MappingAudit::repairSummary() const {
  const std::size_t frames = c_.timeline.frameCount();
  double mean_change = 0;
  for (double c : joint_change_) mean_change += c;
  if (!joint_change_.empty()) mean_change /= static_cast<double>(joint_change_.size());
  const twin::PoseRepairOptions& o = repair_->options();
  nlohmann::json rj;
  rj["settings"] = {{"margin_m", o.margin}, {"allowed_depth_m", o.allowed_depth}, {"tolerance_m", o.tolerance},
                    {"smoothness", o.smoothness}, {"max_iterations", o.max_iterations}};
  rj["frames_repaired"] = repaired_frames_;
  rj["frames_in_collision_after"] = collision_after_;  // a pair deeper than allowed_depth left
  rj["frames_failed"] = failed_frames_;
  rj["share_failed"] = frames ? double(failed_frames_) / frames : 0.0;
  rj["frames_past_a_limit_after"] = limit_after_;
  rj["max_depth_after_m"] = spread(depth_after_);
  rj["joint_change_rad"] = {{"mean", mean_change}, {"max", quantile(joint_change_, 1.0)}};
  rj["validation_after"] = validationJson(after_);
  rj["us_per_frame"] = frames ? repair_seconds_ * 1e6 / frames : 0.0;
  return rj;
}

}  // namespace

nlohmann::json auditLog(const Timeline& timeline, std::shared_ptr<const twin::RobotModel> model,
                        const std::vector<std::string>& mappings, const retarget::WristCalibration& calibration,
                        const std::string& maps_dir, const std::string& out_dir, const std::string& log_name,
                        const AuditOptions& options) {
  const twin::RobotModel& m = *model;
  const twin::CollisionAudit audit(model);
  AuditContext context{timeline, model, audit, twin::standardHumanHand(), {}, options};
  for (HandSide side : options.sides)
    try {
      context.tips[TeleopLog::index(side)] =
          std::make_unique<retarget::FingertipRetargeter>(model, retarget::fingertipOptions(m, side));
    } catch (const std::invalid_argument&) {
      // a hand the robot config does not declare: no validation figures
    }

  nlohmann::json report;
  report["log"] = log_name;
  report["robot"] = m.name;
  report["frames"] = timeline.frameCount();
  report["audited_pairs"] = audit.pairs().size();
  report["allowed_pairs"] = audit.allowedCount();
  std::string csv = "frame,t,mapping,contacts,max_depth_m,limit_excess_rad,fingertip_direction_error_deg,pinch_error_mm,pairs";
  csv += options.repair ? ",repaired_max_depth_m,repair_joint_change_rad\n" : "\n";
  std::vector<ChartPanel> panels(options.repair ? 3 : 2);
  panels[0].name = "max penetration depth (m) per frame";
  panels[1].name = "max joint-limit excess before clamping (rad) per frame";
  if (options.repair) panels[2].name = "max penetration depth after repair (m) per frame";
  nlohmann::json chart_series = nlohmann::json::array();

  int mapping_index = 0;
  for (const std::string& name : mappings) {
    const retarget::HandMapConfig config = retarget::loadHandMap(retarget::resolveHandMap(name, maps_dir));
    std::array<std::shared_ptr<const retarget::HandMap>, 2> maps;
    for (HandSide side : options.sides)
      maps[TeleopLog::index(side)] = std::make_shared<retarget::HandMap>(config, model, side);
    ReplayOptions ro;
    ro.physics = false;
    Replay replay(model, maps, calibration, ro);
    MappingAudit mapping(context, config.name, maps, mapping_index);
    replay.run(timeline, [&](const ReplayFrame& f) {
      mapping.frame(f, csv);
      if (options.on_frame) options.on_frame();
    });
    report["mappings"][config.name] = mapping.summary();
    const ChartSeries& depth = mapping.depthSeries();
    chart_series.push_back({{"mapping", config.name}, {"rgb", {depth.rgb[0], depth.rgb[1], depth.rgb[2]}}});
    panels[0].series.push_back(std::move(mapping.depthSeries()));
    panels[1].series.push_back(std::move(mapping.limitSeries()));
    if (options.repair) panels[2].series.push_back(std::move(mapping.repairedSeries()));
    ++mapping_index;
  }
  nlohmann::json panel_names = nlohmann::json::array();
  for (const auto& p : panels) panel_names.push_back(p.name);
  report["chart"] = {{"file", "audit.png"},
                     {"panels", panel_names},
                     {"x", "frame"},
                     {"series", chart_series}};
  fs::create_directories(out_dir);
  twin::writeFileAtomically((fs::path(out_dir) / "frames.csv").string(), csv);
  writeLineChart((fs::path(out_dir) / "audit.png").string(), panels);
  twin::writeFileAtomically((fs::path(out_dir) / "report.json").string(), report.dump(2) + "\n");
  return report;
}

}  // namespace egotwin::replay
