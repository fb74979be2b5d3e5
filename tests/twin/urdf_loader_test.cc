#include "twin/urdf_loader.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/errors.h"
#include "twin/robot_model.h"

namespace egotwin::twin {
namespace {

using test::TempDir;

int countType(const RobotModel& m, JointType t) {
  int n = 0;
  for (auto type : m.joint_type) n += type == t;
  return n;
}

int countMimic(const RobotModel& m) {
  int n = 0;
  for (int c = 0; c < m.nq; ++c) n += m.isMimic(c);
  return n;
}

// Expects `f` to throw ModelError whose message holds every piece of `parts`.
template <class F>
void expectModelError(F f, std::initializer_list<std::string> parts) {
  try {
    f();
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  }
}

TEST(UrdfLoader, VendorR1ProWithPlaceholderBase) {
  EGOTWIN_REQUIRE_VENDOR();
  const auto m = test::vendorUrdf("galaxea_r1pro/r1pro_placeholder_base.urdf");
  EXPECT_EQ(m->joint_name.size(), 35u);
  EXPECT_EQ(countType(*m, JointType::kRevolute), 21);
  EXPECT_EQ(countType(*m, JointType::kContinuous), 3);
  EXPECT_EQ(countType(*m, JointType::kPrismatic), 4);
  EXPECT_EQ(countType(*m, JointType::kFixed), 7);
  EXPECT_EQ(m->link_name.size(), 36u);
  EXPECT_EQ(m->link_name[0], "base_link");
  EXPECT_TRUE(m->warnings.empty());
}

TEST(UrdfLoader, VendorDg5fBothSides) {
  EGOTWIN_REQUIRE_VENDOR();
  for (const char* file : {"tesollo_dg5f/dg5f_left.urdf", "tesollo_dg5f/dg5f_right.urdf"}) {
    const auto m = test::vendorUrdf(file);
    EXPECT_EQ(countType(*m, JointType::kRevolute), 20) << file;
    EXPECT_EQ(m->nq, 20) << file;
    // Every link has a DAE visual and an STL collision mesh, resolved through package://.
    for (std::size_t l = 0; l < m->link_name.size(); ++l) {
      ASSERT_EQ(m->link_visuals[l].size(), 1u) << m->link_name[l];
      EXPECT_TRUE(m->link_visuals[l][0].mesh) << m->link_name[l];
      EXPECT_NE(m->link_visuals[l][0].mesh_path.find("dg5f_description/meshes"), std::string::npos);
    }
  }
}

TEST(UrdfLoader, VendorInspireMimicJoints) {
  EGOTWIN_REQUIRE_VENDOR();
  for (const char* file : {"inspire_rh56_unitree/inspire_hand_left.urdf",
                           "inspire_rh56_unitree/inspire_hand_right.urdf"}) {
    const auto m = test::vendorUrdf(file);
    EXPECT_EQ(countType(*m, JointType::kRevolute), 12) << file;
    EXPECT_EQ(countMimic(*m), 6) << file;
  }
  const auto m = test::vendorUrdf("inspire_rh56_unitree/inspire_hand_right.urdf");
  const int distal = m->qIndex("R_thumb_distal_joint");
  EXPECT_EQ(m->q_mimic_leader[distal], m->qIndex("R_thumb_proximal_pitch_joint"));
  EXPECT_DOUBLE_EQ(m->q_mimic_multiplier[distal], 2.4);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m->nq);
  q[m->qIndex("R_thumb_proximal_pitch_joint")] = 0.5;
  m->applyMimic(q);
  EXPECT_DOUBLE_EQ(q[distal], 1.2);
  EXPECT_DOUBLE_EQ(q[m->qIndex("R_thumb_intermediate_joint")], 0.8);
}

// The DG-5F's COLLADA visuals say Z_UP; taken in their own axes they sit
// where the STL collision meshes do (an up-axis rotation would swap y and z).
TEST(UrdfLoader, ColladaVisualsAlignWithCollisionMeshes) {
  EGOTWIN_REQUIRE_VENDOR();
  const auto m = test::vendorUrdf("tesollo_dg5f/dg5f_right.urdf");
  const int palm = m->linkIndex("rl_dg_palm");
  const auto [vlo, vhi] = m->link_visuals[palm][0].mesh->bounds();
  const auto [clo, chi] = m->link_collisions[palm][0].mesh->bounds();
  EXPECT_LT((vlo - clo).cwiseAbs().maxCoeff(), 0.005);
  EXPECT_LT((vhi - chi).cwiseAbs().maxCoeff(), 0.005);
}

TEST(UrdfLoader, MissingMeshNamesFileAndLink) {
  EGOTWIN_REQUIRE_VENDOR();
  const std::string path = test::vendorFile("galaxea_r1pro/r1pro.urdf");
  expectModelError([&] { loadUrdf(path, {}); },
                   {"r1pro.urdf", "link 'base_link'", "meshes/base_link.STL", "not found",
                    "--allow-missing-meshes"});
  UrdfOptions allow;
  allow.allow_missing_meshes = true;
  const auto m = compile(loadUrdf(path, allow));
  EXPECT_EQ(m->joint_name.size(), 35u);
  EXPECT_TRUE(m->link_visuals[m->linkIndex("base_link")].empty());
  EXPECT_TRUE(m->link_collisions[m->linkIndex("base_link")].empty());
  ASSERT_EQ(m->warnings.size(), 2u);  // its visual and its collision
  EXPECT_NE(m->warnings[0].find("base_link.STL"), std::string::npos);
}

const char* kTwoLinks = R"(<robot name="two">
  <link name="a"/>
  <link name="b">
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/>
      <geometry><mesh filename="MESH" scale="2 3 4"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material>
    </visual>
  </link>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="LOWER" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>)";

std::string twoLinks(const std::string& mesh, const std::string& lower = "-1") {
  std::string s = kTwoLinks;
  s.replace(s.find("MESH"), 4, mesh);
  s.replace(s.find("LOWER"), 5, lower);
  return s;
}

const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 2 3 4\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TEST(UrdfLoader, MeshScaleOriginAndColour) {
  TempDir dir;
  dir.write("meshes/cube.obj", kCubeObj);
  const auto urdf = dir.write("two.urdf", twoLinks("meshes/cube.obj"));
  const auto d = loadUrdf(urdf, {});
  const auto& g = d.findLink("b")->visuals.at(0);
  ASSERT_TRUE(g.mesh);
  EXPECT_EQ(g.mesh->triangleCount(), 12u);  // six quads, triangulated
  const auto [lo, hi] = g.mesh->bounds();
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(2, 3, 4)));
  EXPECT_TRUE(lo.isZero());
  EXPECT_TRUE(g.X_LG.translation().isApprox(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_NEAR((g.X_LG.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  ASSERT_TRUE(g.color);
  EXPECT_EQ((*g.color)[0], 1.0f);
  EXPECT_EQ(g.material, "red");
  EXPECT_EQ(d.sources.size(), 2u);  // the URDF and its mesh
}

TEST(UrdfLoader, PackageUrisThroughTheModelPath) {
  TempDir dir;
  dir.write("pkgs/my_robot/meshes/cube.obj", kCubeObj);
  const auto urdf = dir.write("elsewhere/two.urdf", twoLinks("package://my_robot/meshes/cube.obj"));
  expectModelError([&] { loadUrdf(urdf, {}); },
                   {"two.urdf", "link 'b' (line 3)", "unknown package 'my_robot'", "--model-path"});
  UrdfOptions options;
  options.model_path = ModelPath({(dir.path() / "pkgs").string()});
  const auto d = loadUrdf(urdf, options);
  EXPECT_TRUE(d.findLink("b")->visuals.at(0).mesh);
  // The folder beside the URDF is searched too, as ROS tools do.
  dir.write("elsewhere/my_robot/meshes/cube.obj", kCubeObj);
  EXPECT_TRUE(loadUrdf(urdf, {}).findLink("b")->visuals.at(0).mesh);
}

TEST(UrdfLoader, MalformedXmlGivesTheLine) {
  TempDir dir;
  const auto urdf = dir.write("bad.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n");
  expectModelError([&] { loadUrdf(urdf, {}); }, {"bad.urdf", "line", "malformed XML"});
}

TEST(UrdfLoader, JointCycleIsRefused) {
  TempDir dir;
  const auto urdf = dir.write("cycle.urdf", R"(<robot name="c">
  <link name="root"/><link name="a"/><link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>)");
  expectModelError([&] { loadUrdf(urdf, {}); }, {"cycle.urdf", "joint cycle", "line"});
}

TEST(UrdfLoader, NonFiniteLimitIsRefused) {
  TempDir dir;
  dir.write("cube.obj", kCubeObj);
  const auto urdf = dir.write("nan.urdf", twoLinks("cube.obj", "nan"));
  expectModelError([&] { loadUrdf(urdf, {}); }, {"nan.urdf", "joint 'j' (line 10)", "lower", "finite"});
}

TEST(UrdfLoader, UnknownLinkInJointIsRefused) {
  TempDir dir;
  const auto urdf = dir.write("dangling.urdf", R"(<robot name="d">
  <link name="a"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint>
</robot>)");
  expectModelError([&] { loadUrdf(urdf, {}); }, {"joint 'j' (line 3)", "child link 'ghost'"});
}

}  // namespace
}  // namespace egotwin::twin
