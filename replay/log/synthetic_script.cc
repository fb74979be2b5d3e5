// Wrist poses in the layout frame and the script of steps the scenarios are
// written in.
#include "replay/log/synthetic_script.h"

#include <stdexcept>

namespace egotwin::replay::synthetic {

namespace {

// The layouts below are written in a layout frame L: the head frame pitched
// up by 28 degrees, its origin 6 cm behind and 2 cm above the head along
// L's axes. An operator looks at the work: in the head frame the wrists come
// out about 20 degrees below the view direction and the objects under them
// within the ZED Mini's vertical field of view (27 degrees either side of
// its axis at HD720, fy = 700 px), as in the paper's ego images, while every
// wrist stays inside the R1 Pro arms' reach (IK converges on all frames of
// the shipped logs).
constexpr double kLayoutPitchDeg = 28;

// The hand frame Hand: x where the fingers point, z out of the thumb side of a
// hand held as for a handshake, y = z × x (the palm side of a right hand).
// It is the Quest grip frame in robot axes. pitch_deg turns the fingers
// down, pronation_deg turns the palm down (both hands alike), inward_deg
// turns the fingers toward the midline.
Eigen::Matrix3d handOrientation(HandSide side, double pitch_deg, double pronation_deg, double inward_deg) {
  const double sign = side == HandSide::kRight ? 1.0 : -1.0;
  return (Eigen::AngleAxisd(sign * inward_deg * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(-sign * pronation_deg * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The R1 Pro wrist (arm_link7) in Hand: the hands point along link7's -z, its
// +x out of the thumb side.
Eigen::Matrix3d wristInHand() { return Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

// Minimum-jerk progress: 0 -> 1 with zero velocity and acceleration at both ends.
double minimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 + s * (-15 + 6 * s));
}

HandTarget blend(const HandTarget& a, const HandTarget& b, double s) {
  HandTarget h;
  h.p = a.p + s * (b.p - a.p);
  h.q = a.q.slerp(s, b.q);
  for (int i = 0; i < 20; ++i) h.shape[i] = a.shape[i] + s * (b.shape[i] - a.shape[i]);
  return h;
}

}  // namespace

Eigen::Isometry3d layoutInHead() {
  Eigen::Isometry3d X_HeadLayout = Eigen::Isometry3d::Identity();
  X_HeadLayout.linear() = Eigen::AngleAxisd(-kLayoutPitchDeg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X_HeadLayout.translation() = X_HeadLayout.linear() * Eigen::Vector3d(-0.06, 0, 0.02);
  return X_HeadLayout;
}

Eigen::Matrix3d humanWristInHand(HandSide side) {
  return Eigen::AngleAxisd(side == HandSide::kRight ? kPi / 2 : -kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

Eigen::Isometry3d wristPose(HandSide side, const Eigen::Vector3d& p_HeadWrist, double pitch_deg, double pronation_deg,
                            double inward_deg) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = handOrientation(side, pitch_deg, pronation_deg, inward_deg) * wristInHand();
  X.translation() = p_HeadWrist;
  return X;
}

void Script::step(const std::string& label, double duration, std::initializer_list<Move> moves) {
  for (const Move& m : moves) {
    HandTarget& t = now_[TeleopLog::index(m.side)];
    if (m.wrist) {
      t.p = m.wrist->translation();
      t.q = Eigen::Quaterniond(m.wrist->linear());
    }
    if (m.shape) t.shape = *m.shape;
  }
  push(label, duration);
}

void Script::returnToStart(const std::string& label, double duration) {
  now_ = start_;
  push(label, duration);
}

void Script::append(const Script& next) {
  const double offset = duration();
  for (Step s : next.steps_) {
    s.start += offset;
    s.end += offset;
    steps_.push_back(s);
  }
  now_ = next.now_;
}

std::array<HandTarget, 2> Script::at(double t) const {
  t = std::fmod(std::max(t, 0.0), duration());
  std::array<HandTarget, 2> from = start_;
  for (const Step& s : steps_) {
    if (t < s.end) {
      const double u = minimumJerk((t - s.start) / (s.end - s.start));
      return {blend(from[0], s.target[0], u), blend(from[1], s.target[1], u)};
    }
    from = s.target;
  }
  return from;
}

std::vector<Subtask> Script::subtasks(double duration) const {
  std::vector<Subtask> out;
  for (int k = 0; k * this->duration() < duration; ++k) {
    const double offset = k * this->duration();
    for (const Step& s : steps_) {
      const double start = quantize(offset + s.start, kMicroseconds);
      if (start >= duration) break;
      const double end = std::min(quantize(offset + s.end, kMicroseconds), duration);
      if (!out.empty() && out.back().text == s.label && out.back().end == start)
        out.back().end = end;
      else
        out.push_back({start, end, s.label});
    }
  }
  return out;
}

void Script::push(const std::string& label, double duration) {
  if (!(duration > 0)) throw std::logic_error("synthetic script: step '" + label + "' has no duration");
  const double start = this->duration();
  steps_.push_back({label, start, quantize(start + duration, kMicroseconds), now_});
}

Eigen::Isometry3d isometry(const HandTarget& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = t.q.toRotationMatrix();
  X.translation() = t.p;
  return X;
}

}  // namespace egotwin::replay::synthetic
