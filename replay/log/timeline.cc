#include "replay/log/timeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace egotwin::replay {
namespace {

using twin::HandSide;

constexpr HandSide kSides[2] = {HandSide::kLeft, HandSide::kRight};

template <class Sample>
std::size_t sortByTime(std::vector<Sample>& samples) {
  std::size_t late = 0;
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (samples[i].t < samples[i - 1].t) ++late;
  if (late > 0)
    std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
  return late;
}

// rad, the angle of the shortest rotation from a to b.
double turnAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.conjugate() * b;
  return 2 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

double maxGloveChange(const GloveSample& a, const GloveSample& b) {  // deg
  double m = 0;
  for (int k = 0; k < retarget::kGloveValues; ++k) m = std::max(m, std::abs(b.values[k] - a.values[k]));
  return m;
}

double maxPointMove(const KeypointSample& a, const KeypointSample& b) {  // m
  double m = 0;
  for (std::size_t k = 0; k < a.points.size(); ++k) m = std::max(m, (b.points[k] - a.points[k]).norm());
  return m;
}

void requirePositive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("Timeline: ") + what + " must be a positive number");
}

}  // namespace

Timeline::Timeline(const TeleopLog& log, double rate_hz) : Timeline(log, [&] {
  TimelineOptions o;
  o.rate_hz = rate_hz;
  return o;
}()) {}

Timeline::Timeline(const TeleopLog& log, const TimelineOptions& options) : log_(log), options_(options) {
  requirePositive(options_.rate_hz, "rate_hz");
  requirePositive(options_.gap_factor, "gap_factor");
  if (!(options_.min_gap_s >= 0) || !std::isfinite(options_.min_gap_s))
    throw std::invalid_argument("Timeline: min_gap_s must be a number >= 0");
  requirePositive(options_.max_glove_rate_deg_s, "max_glove_rate_deg_s");
  requirePositive(options_.max_speed_m_s, "max_speed_m_s");
  requirePositive(options_.max_turn_rad_s, "max_turn_rad_s");

  // Sort, and gather each stream's times.
  auto gather = [&](LogStream s, auto& samples) {
    StreamReport& r = reports_[static_cast<int>(s)];
    r.stream = s;
    r.out_of_order = sortByTime(samples);
    std::vector<double>& ts = times_[static_cast<int>(s)];
    ts.reserve(samples.size());
    for (const auto& x : samples) ts.push_back(x.t);
  };
  for (HandSide side : kSides) {
    gather(gloveStream(side), log_.gloveOf(side));
    gather(controllerStream(side), log_.controllerOf(side));
    gather(keypointsStream(side), log_.keypointsOf(side));
  }
  gather(LogStream::kHeadset, log_.headset);
  gather(LogStream::kRobotState, log_.robot_state.samples);
  std::stable_sort(log_.subtasks.begin(), log_.subtasks.end(),
                   [](const Subtask& a, const Subtask& b) { return a.start < b.start; });

  // Rates, duplicates and gaps from the times alone.
  bool any = false;
  for (int si = 0; si < kLogStreams; ++si) {
    const std::vector<double>& ts = times_[si];
    StreamReport& r = reports_[si];
    r.samples = ts.size();
    r.present = !ts.empty();
    if (!r.present) continue;
    r.first_t = ts.front();
    r.last_t = ts.back();
    // The replay's span is its inputs': the robot's own record is compared
    // against, not replayed.
    if (si != static_cast<int>(LogStream::kRobotState)) {
      t0_ = any ? std::min(t0_, r.first_t) : r.first_t;
      t1_ = any ? std::max(t1_, r.last_t) : r.last_t;
      any = true;
    }
    std::vector<double> dts;
    dts.reserve(ts.size());
    for (std::size_t i = 1; i < ts.size(); ++i) {
      if (ts[i] == ts[i - 1]) ++r.duplicates;
      else dts.push_back(ts[i] - ts[i - 1]);
    }
    if (!dts.empty()) {
      const std::size_t mid = dts.size() / 2;
      std::nth_element(dts.begin(), dts.begin() + mid, dts.end());
      double median = dts[mid];
      if (dts.size() % 2 == 0) median = 0.5 * (median + *std::max_element(dts.begin(), dts.begin() + mid));
      r.median_interval_s = median;
      r.rate_hz = 1 / median;
      r.mean_rate_hz = static_cast<double>(dts.size()) / (r.last_t - r.first_t);
    }
    r.gap_threshold_s = std::max(options_.gap_factor * r.median_interval_s, options_.min_gap_s);
    for (std::size_t i = 1; i < ts.size(); ++i)
      if (ts[i] - ts[i - 1] > r.gap_threshold_s) r.gaps.push_back({ts[i - 1], ts[i]});
  }

  // Jumps, between consecutive samples at distinct times.
  auto jumps = [](StreamReport& r, const auto& samples, auto too_fast) {
    for (std::size_t i = 1; i < samples.size(); ++i) {
      const double dt = samples[i].t - samples[i - 1].t;  // s
      if (dt > 0 && too_fast(samples[i - 1], samples[i], dt)) r.jumps.push_back(samples[i].t);
    }
  };
  const TimelineOptions& o = options_;
  auto pose_too_fast = [&o](const PoseSample& a, const PoseSample& b, double dt) {
    return (b.p - a.p).norm() / dt > o.max_speed_m_s || turnAngle(a.q, b.q) / dt > o.max_turn_rad_s;
  };
  for (HandSide side : kSides) {
    jumps(reports_[static_cast<int>(gloveStream(side))], log_.gloveOf(side),
          [&o](const GloveSample& a, const GloveSample& b, double dt) {
            return maxGloveChange(a, b) / dt > o.max_glove_rate_deg_s;
          });
    jumps(reports_[static_cast<int>(controllerStream(side))], log_.controllerOf(side), pose_too_fast);
    jumps(reports_[static_cast<int>(keypointsStream(side))], log_.keypointsOf(side),
          [&o](const KeypointSample& a, const KeypointSample& b, double dt) {
            return maxPointMove(a, b) / dt > o.max_speed_m_s;
          });
  }
  jumps(reports_[static_cast<int>(LogStream::kHeadset)], log_.headset, pose_too_fast);

  // Frames: [t0, t1] at the rate, the last one at or just before t1 (a
  // span that is a whole number of frames, to rounding, ends on t1).
  if (any) frames_ = static_cast<std::size_t>(std::floor((t1_ - t0_) * options_.rate_hz + 1e-9)) + 1;

  // Frames each stream cannot vouch for.
  for (StreamReport& r : reports_) {
    if (!r.present) {
      r.frames_outside = frames_;
      continue;
    }
    r.frames_outside = firstFrameAtOrAfter(r.first_t) + (frames_ - firstFrameAfter(r.last_t));
    for (const TimeGap& g : r.gaps) r.frames_in_gaps += firstFrameAtOrAfter(g.end) - firstFrameAfter(g.start);
  }
}

double Timeline::frameTime(std::size_t i) const {
  return std::min(t0_ + static_cast<double>(i) / options_.rate_hz, t1_);
}

std::size_t Timeline::firstFrameAfter(double t) const {
  const double guess = std::floor((t - t0_) * options_.rate_hz);
  std::size_t i = guess <= 0 ? 0 : std::min(frames_, static_cast<std::size_t>(guess));
  while (i > 0 && frameTime(i - 1) > t) --i;
  while (i < frames_ && frameTime(i) <= t) ++i;
  return i;
}

std::size_t Timeline::firstFrameAtOrAfter(double t) const {
  const double guess = std::floor((t - t0_) * options_.rate_hz);
  std::size_t i = guess <= 0 ? 0 : std::min(frames_, static_cast<std::size_t>(guess));
  while (i > 0 && frameTime(i - 1) >= t) --i;
  while (i < frames_ && frameTime(i) < t) ++i;
  return i;
}

Timeline::Bracket Timeline::bracket(LogStream s, double t) const {
  const std::vector<double>& ts = times(s);
  Bracket b;
  if (ts.empty()) return b;
  // The last sample at or before t (of repeated times, the later one).
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  if (k == 0) return b;  // before the first sample: hold it, invalid
  b.a = b.b = k - 1;
  if (k == ts.size()) {
    b.valid = t == ts.back();  // on the last sample, else after it
    return b;
  }
  const double dt = ts[k] - ts[k - 1];  // > 0: ts[k] > t >= ts[k - 1]
  if (dt > reports_[static_cast<int>(s)].gap_threshold_s) {
    b.valid = t == ts[k - 1];  // inside a gap: hold the sample before it
    return b;
  }
  b.b = k;
  b.s = (t - ts[k - 1]) / dt;
  b.valid = true;
  return b;
}

int Timeline::subtaskAt(double t) const {
  const auto& st = log_.subtasks;
  // The subtasks that started at or before t, latest first.
  auto it = std::upper_bound(st.begin(), st.end(), t, [](double v, const Subtask& s) { return v < s.start; });
  while (it != st.begin()) {
    --it;
    if (t < it->end) return static_cast<int>(it - st.begin());
  }
  return -1;
}

void Timeline::sample(double t, TimelineFrame& out) const {
  out.index = firstFrameAtOrAfter(t);
  out.t = t;
  for (int i = 0; i < 2; ++i) {
    const HandSide side = kSides[i];
    {
      const LogStream s = gloveStream(side);
      const Bracket b = bracket(s, t);
      out.valid[static_cast<int>(s)] = b.valid;
      const auto& g = log_.gloveOf(side);
      if (g.empty()) {
        out.glove[i].fill(0);
      } else {
        const retarget::GloveValues& va = g[b.a].values;
        const retarget::GloveValues& vb = g[b.b].values;
        for (int k = 0; k < retarget::kGloveValues; ++k) out.glove[i][k] = va[k] + b.s * (vb[k] - va[k]);
      }
    }
    {
      const LogStream s = controllerStream(side);
      const Bracket b = bracket(s, t);
      out.valid[static_cast<int>(s)] = b.valid;
      const auto& c = log_.controllerOf(side);
      if (c.empty()) {
        out.controller_p[i].setZero();
        out.controller_q[i].setIdentity();
      } else {
        out.controller_p[i] = c[b.a].p + b.s * (c[b.b].p - c[b.a].p);
        out.controller_q[i] = b.s == 0 ? c[b.a].q : c[b.a].q.slerp(b.s, c[b.b].q);  // shortest arc
      }
    }
    {
      const LogStream s = keypointsStream(side);
      const Bracket b = bracket(s, t);
      out.valid[static_cast<int>(s)] = b.valid;
      const auto& kp = log_.keypointsOf(side);
      for (std::size_t k = 0; k < out.keypoints[i].size(); ++k)
        out.keypoints[i][k] = kp.empty() ? Eigen::Vector3d::Zero()
                                         : Eigen::Vector3d(kp[b.a].points[k] +
                                                           b.s * (kp[b.b].points[k] - kp[b.a].points[k]));
      out.keypoint_confidence[i] =
          kp.empty() ? 0 : b.s == 0 ? kp[b.a].confidence : std::min(kp[b.a].confidence, kp[b.b].confidence);
    }
  }
  {
    const Bracket b = bracket(LogStream::kHeadset, t);
    out.valid[static_cast<int>(LogStream::kHeadset)] = b.valid;
    const auto& h = log_.headset;
    if (h.empty()) {
      out.headset_p.setZero();
      out.headset_q.setIdentity();
    } else {
      out.headset_p = h[b.a].p + b.s * (h[b.b].p - h[b.a].p);
      out.headset_q = b.s == 0 ? h[b.a].q : h[b.a].q.slerp(b.s, h[b.b].q);
    }
  }
  out.subtask_index = subtaskAt(t);
  out.subtask = out.subtask_index < 0 ? std::string_view() : std::string_view(log_.subtasks[out.subtask_index].text);
}

void Timeline::frame(std::size_t i, TimelineFrame& out) const {
  if (i >= frames_)
    throw std::out_of_range("Timeline: frame " + std::to_string(i) + " of " + std::to_string(frames_));
  sample(frameTime(i), out);
  out.index = i;
}

TimelineFrame Timeline::frame(std::size_t i) const {
  TimelineFrame f;
  frame(i, f);
  return f;
}

}  // namespace egotwin::replay
