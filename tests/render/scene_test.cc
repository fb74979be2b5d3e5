// The GL-free scene: items from the model's visuals at the FK poses, their
// colours (URDF material, else the DAE's, else grey), segment ids per link,
// appended items; and the meshoptimizer levels of detail.
#include "render/scene.h"

#include <gtest/gtest.h>

#include <set>

#include <random>

#include "render/mesh_lod.h"
#include "tests/support/test_support.h"

namespace egotwin::render {
namespace {

std::size_t drawableVisuals(const twin::RobotModel& m) {
  std::size_t n = 0;
  for (const auto& visuals : m.link_visuals)
    for (const auto& g : visuals) n += g.kind != twin::GeometryKind::kMesh || g.mesh;
  return n;
}

TEST(RenderScene, RobotSceneItemsFollowForwardKinematics) {
  const auto model = test::preset("r1pro_tesollo");
  twin::KinematicsData data(*model);
  forwardKinematics(*model, model->neutralConfiguration(), data);
  Scene scene = robotScene(*model, data);
  ASSERT_GT(drawableVisuals(*model), 20u);
  EXPECT_EQ(scene.items.size(), drawableVisuals(*model));
  ASSERT_EQ(scene.segment_names.size(), model->link_name.size() + 1);
  EXPECT_EQ(scene.segment_names[0], "background");

  std::mt19937 rng(3);
  const Eigen::VectorXd q = test::randomConfiguration(*model, rng, 0.1);
  forwardKinematics(*model, q, data);
  updateRobotPoses(scene, data);
  // Independently of the item bookkeeping: walk the model's visuals in order.
  std::size_t i = 0;
  for (std::size_t l = 0; l < model->link_name.size(); ++l)
    for (const auto& g : model->link_visuals[l]) {
      if (g.kind == twin::GeometryKind::kMesh && !g.mesh) continue;
      const SceneItem& item = scene.items.at(i++);
      EXPECT_EQ(scene.segment_names.at(item.segment), model->link_name[l]);
      EXPECT_EQ(item.segment, l + 1);
      const Eigen::Isometry3d expected = data.X_WL[l] * g.X_LG;
      EXPECT_TRUE(item.X_WI.isApprox(expected, 1e-12)) << item.name;
      if (g.color) {
        EXPECT_EQ(partColor(item, 0), *g.color) << item.name;
      } else if (!g.mesh || !g.mesh->parts[0].color) {
        EXPECT_EQ(partColor(item, 0), kDefaultGrey) << item.name;
      }
      if (g.kind == twin::GeometryKind::kBox) {
        EXPECT_EQ(item.shape, Shape::kBox);
      }
      if (g.kind == twin::GeometryKind::kCylinder) {
        EXPECT_EQ(item.shape, Shape::kCylinder);
      }
    }
  // The embedded models carry the vendor's materials: the DG-5F palm is
  // drawn in more than one colour.
  const int palm = scene.findSegment("rl_dg_palm");
  ASSERT_GT(palm, 0);
  std::set<float> reds;
  for (const auto& item : scene.items)
    if (item.segment == palm) reds.insert(partColor(item, 0)[0]);
  EXPECT_GE(reds.size(), 2u);
}

TEST(RenderScene, DaeMaterialsWhenTheUrdfGivesNone) {
  EGOTWIN_REQUIRE_VENDOR();
  const auto model = test::vendorUrdf("tesollo_dg5f/dg5f_right.urdf");
  twin::KinematicsData data(*model);
  forwardKinematics(*model, model->neutralConfiguration(), data);
  const Scene scene = robotScene(*model, data);
  int checked = 0;
  for (const auto& item : scene.items) {
    ASSERT_EQ(item.shape, Shape::kMesh);
    EXPECT_FALSE(item.color) << item.name;  // the vendor URDF names no materials
    for (std::size_t k = 0; k < item.mesh->parts.size(); ++k)
      if (item.mesh->parts[k].color) {
        EXPECT_EQ(partColor(item, k), *item.mesh->parts[k].color);
        ++checked;
      }
  }
  EXPECT_GT(checked, 10);
}

TEST(RenderScene, AppendedItemsAndChecks) {
  Scene scene;
  const auto bowl = scene.addSegment("bowl");
  SceneItem item;
  item.name = "bowl";
  item.shape = Shape::kCylinder;
  item.size = {0.08, 0.08, 0.05};
  item.segment = bowl;
  item.color = twin::Rgba{0.1f, 0.2f, 0.9f, 1};
  EXPECT_EQ(scene.add(item), 0u);
  EXPECT_EQ(scene.findSegment("bowl"), 1);
  EXPECT_EQ(scene.findSegment("plate"), -1);
  EXPECT_EQ(partColor(scene.items[0], 0)[2], 0.9f);
  item.size = {-1, 0, 0};
  EXPECT_THROW(scene.add(item), std::invalid_argument);
  item.size = {0.1, 0.1, 0.1};
  item.segment = 7;
  EXPECT_THROW(scene.add(item), std::invalid_argument);
  item.segment = 0;
  item.shape = Shape::kMesh;
  EXPECT_THROW(scene.add(item), std::invalid_argument);
  // Capsules draw a cylinder and two spheres.
  item.shape = Shape::kCapsule;
  EXPECT_EQ(itemTriangles(item),
            unitMesh(Shape::kCylinder)->triangleCount() + 2 * unitMesh(Shape::kSphere)->triangleCount());
}

TEST(RenderScene, ACamerasHousingIsHiddenFromItsOwnView) {
  const auto model = test::preset("r1pro_tesollo");
  twin::KinematicsData data(*model);
  twin::forwardKinematics(*model, model->neutralConfiguration(), data);
  Scene scene = robotScene(*model, data);
  for (std::size_t c = 0; c < model->cameras.size(); ++c) {
    const int link = model->frame_link[model->camera_frame[c]];
    setCameraHousingVisible(scene, *model, static_cast<int>(c), false);
    int hidden = 0;
    for (const auto& item : scene.items) {
      EXPECT_EQ(item.visible, item.link != link) << model->cameras[c].name << ": " << item.name;
      hidden += !item.visible;
    }
    EXPECT_GT(hidden, 0) << model->cameras[c].name << " sits on a link with visuals";
    setCameraHousingVisible(scene, *model, static_cast<int>(c), true);
    for (const auto& item : scene.items) EXPECT_TRUE(item.visible);
  }
  // The ego camera on zed_link: the head's shell.
  EXPECT_EQ(model->link_name[model->frame_link[model->camera_frame[0]]], "zed_link");
}

TEST(RenderScene, UnitMeshesHaveTheirSizes) {
  auto [lo, hi] = unitMesh(Shape::kBox)->bounds();
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3f::Constant(-0.5f)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f::Constant(0.5f)));
  for (const auto& v : unitMesh(Shape::kSphere)->parts[0].vertices) EXPECT_NEAR(v.norm(), 1.0f, 1e-6);
  std::tie(lo, hi) = unitMesh(Shape::kCylinder)->bounds();
  EXPECT_NEAR(lo.z(), -0.5f, 1e-6);
  EXPECT_NEAR(hi.z(), 0.5f, 1e-6);
  EXPECT_NEAR(hi.x(), 1.0f, 1e-6);
}

TEST(MeshLod, SimplifiesToTheRatioAndStaysOnTheSurface) {
  EGOTWIN_REQUIRE_VENDOR();
  const auto model = test::vendorUrdf("galaxea_r1pro/r1pro_placeholder_base.urdf");
  // The link with the heaviest visual mesh.
  std::shared_ptr<const twin::TriangleMesh> mesh;
  for (const auto& visuals : model->link_visuals)
    for (const auto& g : visuals)
      if (g.mesh && (!mesh || g.mesh->triangleCount() > mesh->triangleCount())) mesh = g.mesh;
  ASSERT_TRUE(mesh);
  ASSERT_GT(mesh->triangleCount(), 5000u);
  const auto welded = weldMesh(*mesh);
  EXPECT_EQ(welded->triangleCount(), mesh->triangleCount());
  EXPECT_LT(welded->vertexCount(), mesh->vertexCount());
  LodOptions lod;
  lod.ratio = 0.1;
  lod.max_error = 0.05;
  const auto simple = simplifyMesh(mesh, lod);
  EXPECT_LE(simple->triangleCount(), mesh->triangleCount() * 0.15);
  EXPECT_GE(simple->triangleCount(), lod.min_triangles);
  // Bounds barely move: within 5% of the extent.
  const auto [lo, hi] = mesh->bounds();
  const auto [slo, shi] = simple->bounds();
  const float extent = (hi - lo).norm();
  EXPECT_LT((slo - lo).norm(), 0.05f * extent);
  EXPECT_LT((shi - hi).norm(), 0.05f * extent);
  // Ratio 1: the same mesh.
  lod.ratio = 1;
  EXPECT_EQ(simplifyMesh(mesh, lod).get(), mesh.get());
}

}  // namespace
}  // namespace egotwin::render
