// egotwin-find-hand-poses: finds one hand's `fist` and `pinch` on its own
// collision geometry (docs/models.md, "Known poses"), from the directions a
// poses file gives, and prints them as poses.yaml entries.
//
//   egotwin-find-hand-poses HAND.urdf --poses POSES.yaml --palm LINK
//       --finger TIP[,TIP...]... --thumb TIP[,TIP...] --index TIP[,TIP...]
//
// Fist: each --finger's joints (those of the poses file's fist on the
// chain from the palm to its tips) move together from 0 toward the limit
// on their side, and stop where the finger's tips first touch the palm
// (bisection to 0.1 mm), or at the limits. Pinch: the index's pinch joints
// move the same way until its tips touch the thumb's, for the thumb's pinch
// joints at each of a range of fractions of their file values; the fraction
// whose pinch leaves the least other contact wins.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>

#include "twin/hand_poses.h"
#include "twin/kinematics.h"
#include "twin/self_collision.h"
#include "twin/urdf_loader.h"

namespace {

using namespace egotwin::twin;
using Joints = std::map<std::string, double>;  // joint -> rad

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

class Finder {
 public:
  explicit Finder(std::shared_ptr<const RobotModel> m) : m_(m), sc_(m), data_(*m) {}

  // The pose's joints that drive a link of `tips`' chains.
  Joints onChains(const Joints& pose, const std::vector<std::string>& tips) const {
    std::set<std::string> chain;
    for (const auto& tip : tips)
      for (int l = m_->linkIndex(tip); l >= 0; l = m_->link_parent[l])
        if (m_->link_joint[l] >= 0) chain.insert(m_->joint_name[m_->link_joint[l]]);
    Joints out;
    for (const auto& [j, v] : pose)
      if (chain.count(j)) out[j] = v;
    return out;
  }
  // Each joint's limit on the side of its value.
  Joints limits(const Joints& direction) const {
    Joints out;
    for (const auto& [j, v] : direction) {
      const int c = m_->qIndex(j);
      out[j] = v >= 0 ? m_->q_upper[c] : m_->q_lower[c];
    }
    return out;
  }
  std::pair<double, double> range(const std::string& joint) const {
    const int c = m_->qIndex(joint);
    return {m_->q_lower[c], m_->q_upper[c]};
  }
  void place(const Joints& joints) {
    Eigen::VectorXd q = m_->neutralConfiguration();
    HandPose p{"", joints};
    applyHandPose(*m_, p, q);
    forwardKinematics(*m_, q, data_);
  }
  double gap(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& x : a)
      for (const auto& y : b) best = std::min(best, sc_.distance(data_, m_->linkIndex(x), m_->linkIndex(y)).distance);
    return best;
  }
  // The deepest contact of any pair but those between `a` and `b` (m, <= 0).
  double otherDepth(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    double worst = 0;
    for (const auto& d : sc_.closePairs(data_, 0)) {
      const std::string &x = m_->link_name[d.link_a], &y = m_->link_name[d.link_b];
      auto in = [](const std::vector<std::string>& s, const std::string& n) {
        return std::find(s.begin(), s.end(), n) != s.end();
      };
      if ((in(a, x) && in(b, y)) || (in(a, y) && in(b, x))) continue;
      worst = std::min(worst, d.distance);
    }
    return worst;
  }
  // The least s in [0, 1] where `fixed` + s * `moving` puts a and b in
  // contact (1 where it never does).
  double firstContact(const Joints& fixed, const Joints& moving, const std::vector<std::string>& a,
                      const std::vector<std::string>& b) {
    auto at = [&](double s) {
      Joints j = fixed;
      for (const auto& [n, v] : moving) j[n] = s * v;
      place(j);
      return gap(a, b);
    };
    double lo = 0, hi = -1;
    for (int k = 1; k <= 100 && hi < 0; ++k)
      if (at(k / 100.0) <= 0) hi = k / 100.0, lo = (k - 1) / 100.0;
    if (hi < 0) return 1;
    for (int it = 0; it < 30 && hi - lo > 1e-5; ++it) (at((lo + hi) / 2) <= 0 ? hi : lo) = (lo + hi) / 2;
    return hi;
  }

 private:
  std::shared_ptr<const RobotModel> m_;
  SelfCollision sc_;
  KinematicsData data_;
};

void print(const char* name, const Joints& joints) {
  std::printf("%s:\n", name);
  // Rounded toward 0, so a value at its limit stays within it.
  for (const auto& [j, v] : joints) std::printf("  %s: %.4f\n", j.c_str(), std::trunc(v * 1e4) / 1e4);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Finds a hand's fist and pinch on its own collision geometry and prints them as poses.yaml entries."};
  std::string urdf, poses_file, palm, thumb, index;
  std::vector<std::string> fingers;
  app.add_option("urdf", urdf, "the hand's URDF")->required()->check(CLI::ExistingFile);
  app.add_option("--poses", poses_file, "poses file whose fist and pinch give the joints and their directions")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--palm", palm, "the palm link")->required();
  app.add_option("--finger", fingers, "TIP[,TIP...]: a finger that closes onto the palm, by its tip links")->required();
  app.add_option("--thumb", thumb, "TIP[,TIP...]: the thumb's tip links")->required();
  app.add_option("--index", index, "TIP[,TIP...]: the index finger's tip links")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    Finder f(compile(loadUrdf(urdf, {})));
    const auto poses = loadHandPoses(poses_file);
    const HandPose &fist = findHandPose(poses, "fist", poses_file), &pinch = findHandPose(poses, "pinch", poses_file);
    Joints fist_out;
    for (const auto& finger : fingers) {
      const auto tips = split(finger);
      const Joints end = f.limits(f.onChains(fist.joints, tips));
      const double s = f.firstContact({}, end, tips, {palm});
      for (const auto& [j, v] : end) fist_out[j] = s * v;
      std::fprintf(stderr, "fist %s: %.3f of the way to the limits\n", finger.c_str(), s);
    }
    print("fist", fist_out);

    const auto thumb_tips = split(thumb), index_tips = split(index);
    const Joints thumb_pose = f.onChains(pinch.joints, thumb_tips);
    const Joints index_end = f.limits(f.onChains(pinch.joints, index_tips));
    double best_depth = -std::numeric_limits<double>::infinity();
    Joints best;
    for (int k = 0; k <= 20; ++k) {
      const double t = 0.5 + 0.05 * k;
      Joints fixed;
      for (const auto& [j, v] : thumb_pose) {
        const auto [lo, hi] = f.range(j);
        fixed[j] = std::clamp(t * v, lo, hi);
      }
      const double s = f.firstContact(fixed, index_end, thumb_tips, index_tips);
      if (s >= 1) continue;
      Joints j = fixed;
      for (const auto& [n, v] : index_end) j[n] = s * v;
      f.place(j);
      const double depth = f.otherDepth(thumb_tips, index_tips);
      if (depth > best_depth) best_depth = depth, best = j;
    }
    if (best.empty()) throw std::runtime_error("no pinch found: the index never reaches the thumb");
    std::fprintf(stderr, "pinch: other contacts at most %.2f mm deep\n", -best_depth * 1e3);
    print("pinch", best);
  } catch (const std::exception& e) {
    std::cerr << "egotwin-find-hand-poses: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
