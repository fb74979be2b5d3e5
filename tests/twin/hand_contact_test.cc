#include "twin/hand_contact.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"
#include "twin/bullet_world.h"
#include "twin/self_collision.h"

namespace egotwin::twin {
namespace {

// The deepest overlap among one hand's contact pairs at q (m, 0 when apart),
// measured by the audit's geometry.
double deepestOverlap(const std::shared_ptr<const RobotModel>& m, const Eigen::VectorXd& q) {
  const SelfCollision geometry(m);
  KinematicsData data(*m);
  forwardKinematics(*m, q, data);
  std::vector<LinkPairDistance> close;
  geometry.closePairs(data, handSelfContactPairs(*m), 0.0, close);
  double deepest = 0;
  for (const auto& d : close) deepest = std::max(deepest, -d.distance);
  return deepest;
}

// Index and middle fingers spread into each other: on the drive's
// constraints they stop at contact, within a fraction of a millimetre,
// and short of their targets, as with Bullet's contact rows.
TEST(HandContact, CrossingFingersStopAtContact) {
  const auto m = test::preset("r1pro_tesollo");
  const int index = m->qIndex("rj_dg_2_1"), middle = m->qIndex("rj_dg_3_1");
  Eigen::VectorXd target = m->neutralConfiguration();
  target[index] = m->q_lower[index];
  target[middle] = m->q_upper[middle];
  EXPECT_GT(deepestOverlap(m, target), 0.002) << "the targets must overlap for this test to mean anything";
  for (bool bullet : {false, true}) {
    WorldOptions o;
    o.hand_self_contact = true;
    o.bullet_hand_contact = bullet;
    World world(m, o);
    world.setTargets(target);
    for (int i = 0; i < 1000; ++i) world.step();
    const Eigen::VectorXd q = world.state().q;
    EXPECT_GT(std::max(std::abs(q[index] - target[index]), std::abs(q[middle] - target[middle])), 0.05) << bullet;
    if (!bullet) EXPECT_LT(deepestOverlap(m, q), 5e-4);
  }
}

// Where no hand pair comes within the margin the constraints do nothing:
// the replay is the same to the bit as without self-contact.
TEST(HandContact, ApartHandsMoveAsWithoutContact) {
  const auto m = test::preset("r1pro_tesollo");
  Eigen::VectorXd target = m->neutralConfiguration();
  for (int c : m->groups.at("right_arm")) target[c] += 0.2;
  Eigen::VectorXd q[2];
  for (bool contact : {false, true}) {
    WorldOptions o;
    o.hand_self_contact = contact;
    World world(m, o);
    world.setTargets(target);
    for (int i = 0; i < 300; ++i) world.step();
    q[contact] = world.state().q;
  }
  EXPECT_EQ(q[0], q[1]);
}

// Velocities that open the hand's gaps are left alone; bad options throw.
TEST(HandContact, SeparatingVelocitiesAreLeftAlone) {
  const auto m = test::preset("r1pro_tesollo");
  const int index = m->qIndex("rj_dg_2_1"), middle = m->qIndex("rj_dg_3_1");
  Eigen::VectorXd q = m->neutralConfiguration();
  HandContact contact(m);
  KinematicsData data(*m);
  forwardKinematics(*m, q, data);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m->nq);
  v[index] = 1;  // index and middle spread away from each other
  v[middle] = -1;
  const Eigen::VectorXd before = v;
  EXPECT_EQ(contact.project(data, 1e-3, v), 0);
  EXPECT_EQ(v, before);
  EXPECT_THROW(HandContact(m, HandContactOptions{-1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace egotwin::twin
