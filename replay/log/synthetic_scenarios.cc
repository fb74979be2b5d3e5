// The scenarios: the hand exercise and the three Ego-Pi tasks as scripts.
#include "replay/log/synthetic_script.h"

#include <stdexcept>

namespace egotwin::replay::synthetic {

namespace {

// The scenarios. Positions are wrists (arm_link7) in the layout frame, m; the
// table top lies 0.56 m below the head and the objects 0.35-0.50 m ahead of
// it. Grasping wrists sit 0.13-0.16 m above an object's centre and 6-8 cm
// behind it, the fingers pointing 45-55 deg down.

constexpr HandSide L = HandSide::kLeft;
constexpr HandSide R = HandSide::kRight;

// Both hands at rest: in front of the chest, relaxed, palms half down.
std::array<HandTarget, 2> restTargets() {
  std::array<HandTarget, 2> rest;
  for (HandSide side : kSides) {
    const double y = kMidline + (side == R ? -0.18 : 0.18);
    const Eigen::Isometry3d X = wristPose(side, {0.40, y, -0.30}, 35, 40, 10);
    HandTarget& t = rest[TeleopLog::index(side)];
    t.p = X.translation();
    t.q = Eigen::Quaterniond(X.linear());
    t.shape = relaxedHand();
  }
  return rest;
}


// The layout varies with the seed: each object by up to `jitter_m` in x and y.
struct Layout {
  Random& rng;
  double jitter_m;
  Eigen::Vector3d at(double x, double y, double z) {
    const double dx = rng.uniform(-jitter_m, jitter_m), dy = rng.uniform(-jitter_m, jitter_m);
    return {x + dx, y + dy, z};
  }
};

// Open, fist, open, a pinch of the thumb to each finger, spread, open; both
// hands together, wrists held still (they sway only).
Task handExercise(const twin::HumanHandModel& hand) {
  std::array<HandTarget, 2> start;
  for (HandSide side : kSides) {
    const double y = kMidline + (side == R ? -0.17 : 0.17);
    const Eigen::Isometry3d X = wristPose(side, {0.42, y, -0.27}, 15, 30, 15);
    HandTarget& t = start[TeleopLog::index(side)];
    t.p = X.translation();
    t.q = Eigen::Quaterniond(X.linear());
    t.shape = openHand();
  }
  Script s(start);
  const HandAngles open = openHand(), fist = fistHand(), spread = spreadHand();
  const HandAngles pinch[4] = {pinchHand(hand, 0), pinchHand(hand, 1), pinchHand(hand, 2), pinchHand(hand, 3)};
  const char* finger_names[4] = {"index", "middle", "ring", "little"};
  auto pose = [&](const std::string& label, const HandAngles& a, double hold) {
    s.step(label, 0.5, {moveHand(L, a), moveHand(R, a)});  // transition
    s.step(label, hold);
  };
  s.step("open hand", 0.8);
  pose("fist", fist, 0.7);
  pose("open hand", open, 0.5);
  for (int f = 0; f < 4; ++f) pose(std::string("pinch thumb to ") + finger_names[f], pinch[f], 0.7);
  pose("spread fingers", spread, 0.7);
  pose("open hand", open, 0.5);
  return {"Open the hands, make a fist, pinch the thumb to each finger, then spread the fingers.", s};
}

// Pick an object with `side` at wrist position `grasp` and put it down at
// `place`: reach (above, then down), grasp, carry (lift, over, down),
// release (open, lift away). The other hand goes back to its rest while
// this one reaches.
struct PickPlace {
  HandSide side;
  Eigen::Vector3d grasp, place;  // m, wrists in the layout frame
  HandAngles grip;
  std::string reach_label, grasp_label, carry_label, release_label;
  double pitch_deg = 50, pronation_deg = 75, inward_deg = 10;
};

void pickAndPlace(Script& s, const PickPlace& t) {
  const HandAngles pre = preshapeHand(), relaxed = relaxedHand();
  const HandSide other = t.side == L ? R : L;
  const Eigen::Isometry3d other_rest = isometry(s.start(other));
  auto at = [&](const Eigen::Vector3d& p, double pitch) {
    return wristPose(t.side, p, pitch, t.pronation_deg, t.inward_deg);
  };
  const Eigen::Isometry3d above = at(t.grasp + Eigen::Vector3d(-0.02, 0, 0.07), t.pitch_deg - 10),
                          grasp = at(t.grasp, t.pitch_deg),
                          lifted = at(t.grasp + Eigen::Vector3d(0, 0, 0.08), t.pitch_deg - 5),
                          over = at(t.place + Eigen::Vector3d(0, 0, 0.05), t.pitch_deg - 5),
                          down = at(t.place, t.pitch_deg),
                          away = at(t.place + Eigen::Vector3d(0, 0, 0.06), t.pitch_deg - 10);
  s.step(t.reach_label, 1.2, {move(t.side, above, pre), move(other, other_rest, s.start(other).shape)});
  s.step(t.reach_label, 0.5, {moveWrist(t.side, grasp)});
  s.step(t.grasp_label, 0.5, {moveHand(t.side, t.grip)});
  s.step(t.grasp_label, 0.2);
  s.step(t.carry_label, 0.5, {moveWrist(t.side, lifted)});
  s.step(t.carry_label, 1.0, {moveWrist(t.side, over)});
  s.step(t.carry_label, 0.4, {moveWrist(t.side, down)});
  s.step(t.release_label, 0.4, {moveHand(t.side, pre)});
  s.step(t.release_label, 0.5, {move(t.side, away, relaxed)});
}

// Three tomatoes: the right hand puts two red ones in the red bowl (on the
// right), the left hand a green one in the green bowl (on the left).
Task tomatoSorting(Random& rng) {
  Layout lay{rng, 0.01};
  const double m = kMidline;
  const Eigen::Vector3d red1 = lay.at(0.40, m - 0.10, -0.40), green = lay.at(0.41, m + 0.08, -0.40),
                        red2 = lay.at(0.40, m - 0.06, -0.40);
  const Eigen::Vector3d red_bowl = lay.at(0.40, m - 0.26, -0.34), green_bowl = lay.at(0.40, m + 0.26, -0.34);
  Script s(restTargets());
  const HandAngles grip = sphereGrasp();
  auto sort = [&](HandSide side, const Eigen::Vector3d& tomato, const Eigen::Vector3d& bowl,
                  const std::string& colour) {
    pickAndPlace(s, {side, tomato, bowl, grip, "reach the " + colour + " tomato", "grasp the " + colour + " tomato",
                     "move to the " + colour + " bowl", "release the " + colour + " tomato"});
  };
  sort(R, red1, red_bowl, "red");
  sort(L, green, green_bowl, "green");
  sort(R, red2, red_bowl, "red");
  s.returnToStart("return to rest", 1.2);
  return {
      "Sort the tomatoes by colour: put the red tomatoes in the red bowl and the green tomatoes in the "
      "green bowl.",
      s};
}

// The left hand opens the box's hinged lid (its front edge lifted up and
// over toward the hinge), the right hand puts the block inside.
Task boxing(Random& rng, const twin::HumanHandModel& hand) {
  Layout lay{rng, 0.01};
  const double m = kMidline;
  const Eigen::Vector3d lid = lay.at(0.37, m + 0.09, -0.37);  // wrist at the lid's front edge
  const Eigen::Vector3d block = lay.at(0.40, m - 0.15, -0.40), inside = lay.at(0.40, m - 0.04, -0.36);
  Script s(restTargets());
  const HandAngles pre = preshapeHand(), pinch = pinchHand(hand, 0, 0.02), relaxed = relaxedHand();
  // The lid's front edge swings up about the hinge on the box's far side,
  // 0.14 m further ahead: the wrist follows it up and forward, the fingers
  // turning from 45 deg down to level.
  const Eigen::Isometry3d lid_above = wristPose(L, lid + Eigen::Vector3d(-0.01, 0, 0.06), 40, 80, 10),
                          lid_grasp = wristPose(L, lid, 45, 80, 10),
                          lid_half = wristPose(L, lid + Eigen::Vector3d(0.04, 0, 0.08), 25, 80, 10),
                          lid_open = wristPose(L, lid + Eigen::Vector3d(0.10, 0, 0.12), 5, 80, 10),
                          lid_away = wristPose(L, lid + Eigen::Vector3d(0.03, 0.02, 0.10), 20, 60, 10);
  s.step("reach the lid", 1.2, {move(L, lid_above, pre)});
  s.step("reach the lid", 0.5, {moveWrist(L, lid_grasp)});
  s.step("open the box", 0.4, {moveHand(L, pinch)});
  s.step("open the box", 0.6, {moveWrist(L, lid_half)});
  s.step("open the box", 0.6, {moveWrist(L, lid_open)});
  s.step("open the box", 0.4, {moveHand(L, pre)});
  s.step("open the box", 0.5, {move(L, lid_away, relaxed)});
  // The left hand goes back to rest while the right one reaches.
  pickAndPlace(s, {R, block, inside, tripodGrasp(hand), "reach the block", "grasp the block",
                   "place the block in the box", "release the block"});
  s.returnToStart("return to rest", 1.2);
  return {"Open the box, then place the block inside.", s};
}

// The right hand puts the small box into the big box, then the left hand
// puts the bear doll in beside it.
Task packaging(Random& rng) {
  Layout lay{rng, 0.01};
  const double m = kMidline;
  const Eigen::Vector3d small_box = lay.at(0.40, m - 0.20, -0.40), small_in = lay.at(0.41, m - 0.05, -0.36);
  const Eigen::Vector3d bear = lay.at(0.39, m + 0.22, -0.36), bear_in = lay.at(0.41, m + 0.06, -0.33);
  Script s(restTargets());
  pickAndPlace(s, {R, small_box, small_in, boxGrasp(), "reach the small box", "grasp the small box",
                   "place the small box in the big box", "release the small box"});
  pickAndPlace(s, {L, bear, bear_in, squeezeGrasp(), "reach the bear doll", "grasp the bear doll",
                   "place the bear doll in the big box", "release the bear doll", 45, 70, 10});
  s.returnToStart("return to rest", 1.2);
  return {"Put the small box into the big box first, then the bear doll.", s};
}

}  // namespace

Task withCalibrationSegment(const Task& task, const twin::HumanHandModel& hand) {
  Script s({task.script.start(L), task.script.start(R)});
  const HandAngles open = openHand(), fist = fistHand(), spread = spreadHand();
  const HandAngles pinch[4] = {pinchHand(hand, 0), pinchHand(hand, 1), pinchHand(hand, 2), pinchHand(hand, 3)};
  const char* finger_names[4] = {"index", "middle", "ring", "little"};
  auto pose = [&](const std::string& name, const HandAngles& a) {
    const std::string label = "calibrate: " + name;
    s.step(label, 0.5, {moveHand(L, a), moveHand(R, a)});
    s.step(label, 2.5);
  };
  for (int round = 0; round < 2; ++round) {
    pose("open hand", open);
    pose("fist", fist);
    for (int f = 0; f < 4; ++f) pose(std::string("pinch thumb to ") + finger_names[f], pinch[f]);
    pose("spread fingers", spread);
  }
  s.returnToStart("rest", 0.8);
  s.append(task.script);
  return {task.instruction, s};
}

Task makeTask(SynthScenario scenario, unsigned seed, const twin::HumanHandModel& hand) {
  Random layout_rng(seed, scenario, kLayoutStream);
  switch (scenario) {
    case SynthScenario::kHandExercise: return handExercise(hand);
    case SynthScenario::kTomatoSorting: return tomatoSorting(layout_rng);
    case SynthScenario::kBoxing: return boxing(layout_rng, hand);
    case SynthScenario::kPackaging: return packaging(layout_rng);
  }
  throw std::invalid_argument("unknown synthetic scenario");
}

}  // namespace egotwin::replay::synthetic
