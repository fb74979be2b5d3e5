#include "twin/task_scene.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/errors.h"

namespace egotwin::twin {
namespace {

std::string scenesDir() { return test::assetsDir() + "/scenes"; }

// World-frame bounds of an object, from its parts' own corners and radii.
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds(const SceneObject& o) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  auto add = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Geometry& g : o.parts) {
    const Eigen::Isometry3d X = o.X_WO * g.X_LG;
    switch (g.kind) {
      case GeometryKind::kSphere:
        add(X.translation() - Eigen::Vector3d::Constant(g.size.x()));
        add(X.translation() + Eigen::Vector3d::Constant(g.size.x()));
        break;
      case GeometryKind::kBox:
        for (int c = 0; c < 8; ++c)
          add(X * Eigen::Vector3d((c & 1 ? 0.5 : -0.5) * g.size.x(), (c & 2 ? 0.5 : -0.5) * g.size.y(),
                                  (c & 4 ? 0.5 : -0.5) * g.size.z()));
        break;
      case GeometryKind::kCylinder:
        for (int c = 0; c < 8; ++c)
          add(X * Eigen::Vector3d((c & 1 ? 1 : -1) * g.size.x(), (c & 2 ? 1 : -1) * g.size.x(),
                                  (c & 4 ? 0.5 : -0.5) * g.size.z()));
        break;
      case GeometryKind::kMesh:
        for (const auto& part : g.mesh->parts)
          for (const auto& v : part.vertices) add(X * v.cast<double>());
        break;
    }
  }
  return {lo, hi};
}

// The closed mesh's volume by the divergence theorem (positive when every
// triangle winds counter-clockwise seen from outside).
double signedVolume(const TriangleMesh& mesh) {
  double v = 0;
  for (const auto& part : mesh.parts)
    for (std::size_t i = 0; i + 2 < part.indices.size(); i += 3) {
      const Eigen::Vector3d a = part.vertices[part.indices[i]].cast<double>(),
                            b = part.vertices[part.indices[i + 1]].cast<double>(),
                            c = part.vertices[part.indices[i + 2]].cast<double>();
      v += a.dot(b.cross(c)) / 6;
    }
  return v;
}

TEST(TaskScene, ThePapersThreeScenesShip) {
  EXPECT_EQ(sceneNames(scenesDir()), (std::vector<std::string>{"boxing", "packaging", "tomato_sorting"}));
  const std::map<std::string, std::vector<std::string>> expected = {
      {"tomato_sorting", {"red_tomato_1", "red_tomato_2", "green_tomato", "red_bowl", "green_bowl"}},
      {"boxing", {"box", "lid", "block"}},
      {"packaging", {"large_box", "small_box", "bear_doll"}}};
  for (const auto& [name, objects] : expected) {
    const TaskScene scene = loadTaskScene(scenesDir() + "/" + name + ".yaml");
    EXPECT_EQ(scene.name, name);
    EXPECT_FALSE(scene.description.empty());
    ASSERT_TRUE(scene.find("table")) << name;
    for (const auto& o : objects) EXPECT_TRUE(scene.find(o)) << name << ": " << o;
    EXPECT_EQ(scene.objects.size(), objects.size() + 1) << name;
  }
}

TEST(TaskScene, ObjectsRestOnTheTableTopAndApart) {
  for (const auto& name : sceneNames(scenesDir())) {
    const TaskScene scene = loadTaskScene(scenesDir() + "/" + name + ".yaml");
    const auto [table_lo, table_hi] = bounds(*scene.find("table"));
    EXPECT_NEAR(table_lo.z(), 0, 1e-9) << name << ": the table stands on the floor";
    std::vector<std::pair<std::string, std::pair<Eigen::Vector3d, Eigen::Vector3d>>> boxes;
    for (const auto& o : scene.objects) {
      if (o.name == "table") continue;
      const auto b = bounds(o);
      // The lid lies on its box; everything else stands on the table.
      if (o.name != "lid") EXPECT_NEAR(b.first.z(), table_hi.z(), 1e-6) << name << ": " << o.name;
      EXPECT_GT(b.first.x(), table_lo.x()) << name << ": " << o.name;
      EXPECT_LT(b.second.x(), table_hi.x()) << name << ": " << o.name;
      EXPECT_GT(b.first.y(), table_lo.y()) << name << ": " << o.name;
      EXPECT_LT(b.second.y(), table_hi.y()) << name << ": " << o.name;
      boxes.emplace_back(o.name, b);
    }
    for (std::size_t i = 0; i < boxes.size(); ++i)
      for (std::size_t k = i + 1; k < boxes.size(); ++k) {
        const auto& a = boxes[i].second;
        const auto& b = boxes[k].second;
        const bool apart = (a.second.array() < b.first.array()).any() || (b.second.array() < a.first.array()).any();
        const bool lid_on_box = (boxes[i].first == "box" && boxes[k].first == "lid");
        if (!lid_on_box)
          EXPECT_TRUE(apart) << name << ": " << boxes[i].first << " overlaps " << boxes[k].first;
      }
  }
}

TEST(TaskScene, TheBowlMeshIsClosedAndFacesOut) {
  const TaskScene scene = loadTaskScene(scenesDir() + "/tomato_sorting.yaml");
  const Geometry& bowl = scene.find("red_bowl")->parts.at(0);
  ASSERT_EQ(bowl.kind, GeometryKind::kMesh);
  ASSERT_TRUE(bowl.mesh);
  // Pappus: a 4 mm wall on a 16 cm, 6 cm tall bowl holds roughly
  // 2 pi * r_mean * area ~ 2 pi * 0.06 m * (0.004 m * 0.11 m) = 166 cm^3.
  const double v = signedVolume(*bowl.mesh);
  EXPECT_GT(v, 120e-6);
  EXPECT_LT(v, 220e-6);
  const auto [lo, hi] = bowl.mesh->bounds();
  EXPECT_NEAR(hi.x() - lo.x(), 0.16, 1e-3);
  EXPECT_NEAR(hi.z() - lo.z(), 0.06, 1e-6);
  EXPECT_EQ(scene.find("green_bowl")->parts[0].mesh, bowl.mesh) << "one mesh read once";
  ASSERT_TRUE(bowl.color);
  EXPECT_FLOAT_EQ((*bowl.color)[0], 0.78f);
}

TEST(TaskScene, PartsInheritTheObjectsColourAndKeepTheirPoses) {
  test::TempDir dir;
  const std::string path = dir.write("s.yaml", R"(name: probe
objects:
  - name: thing
    xyz: [1, 2, 3]
    rpy: [0, 0, 1.5707963267948966]
    color: [0.1, 0.2, 0.3]
    parts:
      - {box: [0.1, 0.2, 0.3], xyz: [0.5, 0, 0]}
      - {cylinder: [0.05, 0.4], color: [1, 1, 1, 0.5]}
  - name: ball
    sphere: 0.1
    xyz: [0, 0, 1]
)");
  const TaskScene s = loadTaskScene(path);
  const SceneObject& thing = *s.find("thing");
  EXPECT_EQ(thing.line, 3);
  ASSERT_EQ(thing.parts.size(), 2u);
  EXPECT_TRUE((*thing.parts[0].color == Rgba{0.1f, 0.2f, 0.3f, 1.0f}));
  EXPECT_TRUE((*thing.parts[1].color == Rgba{1, 1, 1, 0.5f}));
  // The box's centre: the object frame turned 90 degrees about z, so its x is the world's y.
  const Eigen::Vector3d centre = (thing.X_WO * thing.parts[0].X_LG).translation();
  EXPECT_TRUE(centre.isApprox(Eigen::Vector3d(1, 2.5, 3), 1e-12)) << centre.transpose();
  EXPECT_EQ(thing.parts[1].size, Eigen::Vector3d(0.05, 0.05, 0.4));
  const SceneObject& ball = *s.find("ball");
  EXPECT_EQ(ball.parts[0].kind, GeometryKind::kSphere);
  EXPECT_TRUE(ball.parts[0].X_LG.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_DOUBLE_EQ(ball.X_WO.translation().z(), 1);
}

TEST(TaskScene, BadFilesNameTheLineAndField) {
  test::TempDir dir;
  auto error = [&](const std::string& body) {
    const std::string path = dir.write("bad.yaml", "name: bad\nobjects:\n" + body);
    try {
      loadTaskScene(path);
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << "no error for:\n" << body;
    return std::string();
  };
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  std::string e = error("  - name: a\n    sphere: 0.1\n    colour: [1, 0, 0]\n");
  EXPECT_TRUE(has(e, "line 5") && has(e, "colour") && has(e, "unknown key")) << e;
  e = error("  - name: a\n    xyz: [0, 0, 1]\n");
  EXPECT_TRUE(has(e, "no shape")) << e;
  e = error("  - name: a\n    parts:\n      - {box: [1, 1, 1], sphere: 1}\n");
  EXPECT_TRUE(has(e, "line 5") && has(e, "more than one shape")) << e;
  e = error("  - name: a\n    box: [0.1, -0.2, 0.1]\n");
  EXPECT_TRUE(has(e, "line 4") && has(e, "box[1]") && has(e, "positive")) << e;
  e = error("  - name: a\n    sphere: 0.1\n    color: [1.5, 0, 0]\n");
  EXPECT_TRUE(has(e, "line 5") && has(e, "[0, 1]")) << e;
  e = error("  - name: a\n    sphere: 0.1\n  - name: a\n    sphere: 0.2\n");
  EXPECT_TRUE(has(e, "line 5") && has(e, "duplicate object name 'a'")) << e;
  e = error("  - name: a\n    mesh: nowhere.obj\n");
  EXPECT_TRUE(has(e, "line 4") && has(e, "mesh file not found") && has(e, "nowhere.obj")) << e;
  e = error("  - name: a\n    cylinder: [0.1]\n");
  EXPECT_TRUE(has(e, "cylinder") && has(e, "2 numbers")) << e;
  e = error("");
  EXPECT_TRUE(has(e, "objects") && has(e, "list of objects")) << e;
}

}  // namespace
}  // namespace egotwin::twin
