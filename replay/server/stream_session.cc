#include "replay/server/stream_session.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "replay/log/assets.h"
#include "replay/pipeline/replay_engine.h"
#include "replay/pipeline/robot_loading.h"
#include "retarget/dg5f_angles.h"
#include "retarget/manus.h"
#include "twin/human_hand.h"

namespace egotwin::replay {

using twin::HandSide;

namespace {

constexpr std::array<HandSide, 2> kSides = {HandSide::kLeft, HandSide::kRight};

std::vector<double> numbers(const nlohmann::json& j, const std::string& field, std::size_t n) {
  if (!j.is_array() || j.size() != n)
    throw std::invalid_argument(field + ": expected an array of " + std::to_string(n) + " numbers");
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!j[i].is_number()) throw std::invalid_argument(field + "[" + std::to_string(i) + "]: expected a number");
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i])) throw std::invalid_argument(field + "[" + std::to_string(i) + "]: not finite");
  }
  return v;
}

}  // namespace

std::shared_ptr<const StreamRig> buildStreamRig(const std::string& robot, const std::string& mapping,
                                                const std::string& calibration) {
  auto rig = std::make_shared<StreamRig>();
  const std::string assets = findAssetsDir();
  RobotRequest request;
  request.robot = robot.empty() ? "r1pro_tesollo" : robot;
  rig->model = loadRobot(request);
  const std::string name =
      mapping.empty() ? defaultHandMap(*rig->model, retarget::HandMapInput::kManus, assets + "/maps") : mapping;
  const retarget::HandMapConfig config = retarget::loadHandMap(retarget::resolveHandMap(name, assets + "/maps"));
  rig->mapping = config.name;
  std::array<std::shared_ptr<const retarget::HandMap>, 2> maps;
  for (HandSide side : kSides)
    maps[TeleopLog::index(side)] = std::make_shared<retarget::HandMap>(config, rig->model, side);
  rig->teleop = makeTeleopRig(rig->model, maps, retarget::loadWristCalibration(
      calibration.empty() ? assets + "/calibration/quest_r1pro.yaml" : calibration));
  rig->audit = std::make_shared<twin::CollisionAudit>(rig->model);
  return rig;
}

StreamSample parseStreamSample(const nlohmann::json& m) {
  StreamSample s;
  if (!m.is_object()) throw std::invalid_argument("a sample: expected a JSON object");
  if (!m.contains("t") || !m["t"].is_number()) throw std::invalid_argument("t: expected a number (s)");
  s.t = m["t"].get<double>();
  for (HandSide side : kSides) {
    const int i = TeleopLog::index(side);
    const std::string glove = std::string("glove_") + twin::toString(side);
    if (m.contains(glove) && !m[glove].is_null()) {
      const auto v = numbers(m[glove], glove, retarget::kGloveValues);
      std::array<double, 20> a{};
      std::copy(v.begin(), v.end(), a.begin());
      s.glove[i] = a;
    }
    const std::string kp = std::string("keypoints_") + twin::toString(side);
    if (m.contains(kp) && !m[kp].is_null()) {
      const auto& k = m[kp];
      if (!k.is_array() || k.size() != 21)
        throw std::invalid_argument(kp + ": expected 21 keypoints [x, y, z] (m, HaMeR/MANO order)");
      twin::HandKeypoints points;
      for (std::size_t j = 0; j < 21; ++j) {
        const auto v = numbers(k[j], kp + "[" + std::to_string(j) + "]", 3);
        points[j] = Eigen::Vector3d(v[0], v[1], v[2]);
      }
      s.keypoints[i] = points;
    }
    const std::string ctrl = std::string("controller_") + twin::toString(side);
    if (m.contains(ctrl) && !m[ctrl].is_null()) {
      const auto& c = m[ctrl];
      if (!c.is_object() || !c.contains("p") || !c.contains("q"))
        throw std::invalid_argument(ctrl + ": expected {\"p\": [x, y, z], \"q\": [x, y, z, w]}");
      const auto p = numbers(c["p"], ctrl + ".p", 3);
      const auto q = numbers(c["q"], ctrl + ".q", 4);
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (quat.norm() < 1e-6) throw std::invalid_argument(ctrl + ".q: not a rotation (zero quaternion)");
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = quat.normalized().toRotationMatrix();
      X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
      s.controller[i] = X;
    }
  }
  return s;
}

StreamSession::StreamSession(std::shared_ptr<const StreamRig> rig)
    : rig_(std::move(rig)), teleop_(rig_->teleop), data_(*rig_->model) {
  out_.q = teleop_.q();
}

const StreamTargets& StreamSession::step(const StreamSample& sample) {
  const twin::RobotModel& m = *rig_->model;
  // The tracker's step limit wants the time since the last sample; a
  // client clock that jumps or repeats is bounded to a sane range.
  const double dt = last_t_ < 0 ? 0.01 : std::clamp(sample.t - last_t_, 1e-3, 0.1);
  last_t_ = sample.t;
  out_.t = sample.t;
  out_.clamped.clear();
  out_.refused.clear();
  TeleopInput input;
  for (int s = 0; s < 2; ++s) {
    if (sample.glove[s]) input[s].glove = &*sample.glove[s];
    if (sample.keypoints[s]) input[s].keypoints = &*sample.keypoints[s];
    if (sample.controller[s]) input[s].X_HeadsetController = &*sample.controller[s];
  }
  const std::array<SideStep, 2>& sides = teleop_.step(input, dt);
  for (HandSide side : kSides) {
    const int s = TeleopLog::index(side);
    const SideStep& st = sides[s];
    if (st.hand_from_stream) {
      const retarget::HandMap& map = *rig_->teleop->map(side);
      for (int o = 0; o < map.outputs(); ++o)
        if (st.hand->clamped[o]) out_.clamped.push_back(map.jointName(o));
    } else if (st.hand_refused) {
      out_.refused.push_back(std::string(twin::toString(side)) + ": " + st.problem);
    }
    out_.arm_tracked[s] = st.arm_from_stream;
    if (st.arm_from_stream) out_.ik[s] = st.ik;
  }
  out_.q = teleop_.q();
  if (filter_) {
    // The client's clock, so that a late-arriving sample filters with its own dt.
    out_.q = filter_->filter(out_.q, sample.t);
    m.applyMimic(out_.q);
  }
  if (repair_) {
    out_.repair = repair_->repair(out_.q, repaired_last_.size() ? &repaired_last_ : nullptr);
    repaired_last_ = out_.q;
  }
  twin::forwardKinematics(m, out_.q, data_);
  std::vector<twin::LinkPairDistance> close;
  rig_->audit->check(data_, 0.0, close, &cache_);
  out_.collisions.clear();
  for (const auto& d : close)
    if (d.distance < 0) out_.collisions.push_back(d);
  return out_;
}

void StreamSession::setRepair(const std::optional<twin::PoseRepairOptions>& options) {
  repair_.reset();
  repaired_last_.resize(0);
  if (options) repair_ = std::make_unique<twin::PoseRepair>(*rig_->audit, *options);
}

void StreamSession::setFilter(const std::optional<retarget::OneEuroOptions>& options) {
  filter_.reset();
  if (options) filter_.emplace(*options);
}

nlohmann::json StreamSession::jointNames() const {
  const twin::RobotModel& m = *rig_->model;
  nlohmann::json arms, hands;
  for (HandSide side : kSides) {
    const int s = TeleopLog::index(side);
    nlohmann::json a = nlohmann::json::array(), h = nlohmann::json::array();
    for (int c : rig_->teleop->arms[s]->coordinates()) a.push_back(m.joint_name[m.q_joint[c]]);
    for (int o = 0; o < rig_->teleop->maps[s]->outputs(); ++o) h.push_back(rig_->teleop->maps[s]->jointName(o));
    arms[twin::toString(side)] = a;
    hands[twin::toString(side)] = h;
  }
  return {{"arm", arms}, {"hand", hands}};
}

nlohmann::json StreamSession::targetsJson(const StreamTargets& t) const {
  nlohmann::json arm, hand;
  for (HandSide side : kSides) {
    const int s = TeleopLog::index(side);
    nlohmann::json a = nlohmann::json::array(), h = nlohmann::json::array();
    for (int c : rig_->teleop->arms[s]->coordinates()) a.push_back(t.q[c]);
    for (int o = 0; o < rig_->teleop->maps[s]->outputs(); ++o) h.push_back(t.q[rig_->teleop->maps[s]->coordinate(o)]);
    arm[twin::toString(side)] = a;
    hand[twin::toString(side)] = h;
  }
  return {{"arm_q", arm}, {"hand_q", hand}};
}

}  // namespace egotwin::replay
