#include "twin/urdf_writer.h"

#include <gtest/gtest.h>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <random>

#include "tests/support/test_support.h"
#include "twin/kinematics.h"
#include "twin/urdf_loader.h"

namespace egotwin::twin {
namespace {

std::shared_ptr<const RobotModel> reread(const RobotModel& m) {
  return compile(parseUrdf(writeUrdf(m), "written.urdf", UrdfOptions{}));
}

void expectSamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol, const std::string& what) {
  EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), tol) << what;
}

void expectSameGeometry(const std::vector<Geometry>& a, const std::vector<Geometry>& b, const std::string& link) {
  ASSERT_EQ(a.size(), b.size()) << link;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind) << link;
    EXPECT_LT((a[i].size - b[i].size).norm(), 1e-15) << link;
    expectSamePose(a[i].X_LG, b[i].X_LG, 1e-13, link + " geometry");
    EXPECT_EQ(a[i].color.has_value(), b[i].color.has_value()) << link;
    if (a[i].color && b[i].color) {
      EXPECT_EQ(*a[i].color, *b[i].color) << link;
    }
  }
}

class UrdfWriterPreset : public ::testing::TestWithParam<const char*> {};

// The written file compiles back, through our own loader, to the same
// tree, coordinates, limits, mimic gears, inertials and geometry.
TEST_P(UrdfWriterPreset, ReadsBackToTheSameModel) {
  const auto m = test::preset(GetParam());
  const auto r = reread(*m);
  ASSERT_EQ(r->link_name, m->link_name);
  ASSERT_EQ(r->joint_name, m->joint_name);
  ASSERT_EQ(r->nq, m->nq);
  EXPECT_EQ(r->joint_type, m->joint_type);
  EXPECT_EQ(r->link_parent, m->link_parent);
  EXPECT_EQ(r->q_joint, m->q_joint);
  EXPECT_EQ(r->q_mimic_leader, m->q_mimic_leader);
  EXPECT_EQ(r->q_lower, m->q_lower);
  EXPECT_EQ(r->q_upper, m->q_upper);
  EXPECT_EQ(r->q_mimic_multiplier, m->q_mimic_multiplier);
  EXPECT_EQ(r->q_mimic_offset, m->q_mimic_offset);
  EXPECT_EQ(r->joint_effort, m->joint_effort);
  EXPECT_EQ(r->joint_velocity, m->joint_velocity);
  for (std::size_t j = 0; j < m->joint_name.size(); ++j) {
    expectSamePose(r->joint_X_PJ[j], m->joint_X_PJ[j], 1e-13, m->joint_name[j]);
    EXPECT_LT((r->joint_axis[j] - m->joint_axis[j]).norm(), 1e-15) << m->joint_name[j];
  }
  for (std::size_t l = 0; l < m->link_name.size(); ++l) {
    const Inertial &a = m->link_inertial[l], &b = r->link_inertial[l];
    EXPECT_EQ(a.present, b.present) << m->link_name[l];
    EXPECT_EQ(a.mass, b.mass) << m->link_name[l];
    EXPECT_LT((a.inertia - b.inertia).cwiseAbs().maxCoeff(), 1e-15) << m->link_name[l];
    expectSamePose(a.X_LCom, b.X_LCom, 1e-13, m->link_name[l] + " inertial");
    expectSameGeometry(m->link_visuals[l], r->link_visuals[l], m->link_name[l]);
    expectSameGeometry(m->link_collisions[l], r->link_collisions[l], m->link_name[l]);
  }
}

// KDL (orocos-kdl through kdl_parser) reads the written file and places
// every link where our FK of the original model does.
TEST_P(UrdfWriterPreset, KdlReadsTheWrittenFile) {
  const auto m = test::preset(GetParam());
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(writeUrdf(*m), tree));
  KDL::TreeFkSolverPos_recursive fk(tree);
  std::vector<int> kdl_index(m->nq, -1);
  for (const auto& [name, element] : tree.getSegments()) {
    const auto& joint = element.segment.getJoint();
    if (joint.getType() != KDL::Joint::None) kdl_index[m->qIndex(joint.getName())] = element.q_nr;
  }
  std::mt19937 rng(3);
  KinematicsData data(*m);
  KDL::JntArray q_kdl(tree.getNrOfJoints());
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*m, rng);
    for (int c = 0; c < m->nq; ++c) q_kdl(kdl_index[c]) = q[c];
    forwardKinematics(*m, q, data);
    for (std::size_t l = 1; l < m->link_name.size(); ++l) {
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(q_kdl, f, m->link_name[l]), 0) << m->link_name[l];
      Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
      for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) X(i, k) = f.M(i, k);
        X(i, 3) = f.p[i];
      }
      worst = std::max(worst, (X - data.X_WL[l].matrix()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Embedded, UrdfWriterPreset, ::testing::Values("r1pro_tesollo", "r1pro_inspire"));

// A rotation at the gimbal lock (pitch = +-90 degrees) still reads back.
TEST(UrdfWriter, GimbalLockedOriginsReadBack) {
  const auto m = test::preset("r1pro_tesollo");
  auto copy = std::make_shared<RobotModel>(*m);
  const Eigen::Isometry3d X(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  copy->joint_X_PJ[1].linear() = X.linear();
  const auto r = reread(*copy);
  expectSamePose(r->joint_X_PJ[1], copy->joint_X_PJ[1], 1e-12, "gimbal-locked joint");
}

}  // namespace
}  // namespace egotwin::twin
