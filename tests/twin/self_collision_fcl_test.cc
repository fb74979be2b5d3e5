// SelfCollision against FCL 0.7: on the vendor DG-5F, contacts and distances
// against FCL on the exact collision meshes (BVH, OBBRSS), penetration
// depths against FCL's own GJK/EPA (libccd) on the same convex pieces; on
// the embedded models' primitives, distances and depths against FCL's
// shapes; and the decomposition's disk cache.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "tests/support/fcl_reference.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/convex_decomposition.h"
#include "twin/decomposition_cache.h"
#include "twin/self_collision.h"
#include "twin/urdf_loader.h"

namespace egotwin::twin {
namespace {

const char* kRightHand = "tesollo_dg5f/dg5f_right.urdf";

std::shared_ptr<const RobotModel> vendorHand() { return test::vendorUrdf(kRightHand); }

// One SelfCollision of the vendor hand for the whole suite (its first build
// decomposes the meshes, or reads them from the cache folder).
const SelfCollision& vendorGeometry() {
  static const SelfCollision sc(vendorHand());
  return sc;
}

// 300 configurations of the right hand, half uniform in its limits, half
// random glove values through manus_dg5f_egopi: the link pairs in contact
// against FCL's collide() on the meshes, and for pairs FCL finds apart
// within 2 cm, the distance against FCL's mesh distance.
TEST(SelfCollisionFcl, ContactsAndDistancesMatchFclOnTheVendorMeshes) {
  EGOTWIN_REQUIRE_VENDOR();
  const SelfCollision& sc = vendorGeometry();
  const auto qs = test::dg5fConfigurations(vendorHand(), 300, 20261215);
  const test::FclComparison c = test::compareWithFcl(sc, qs, 0.02, 2);
  RecordProperty("pairs", static_cast<int>(sc.pairs().size()));
  RecordProperty("fcl_contacts", static_cast<int>(c.fcl_contacts));
  RecordProperty("our_contacts", static_cast<int>(c.our_contacts));
  RecordProperty("precision", std::to_string(c.precision()));
  RecordProperty("recall", std::to_string(c.recall()));
  RecordProperty("max_separated_error_mm", std::to_string(c.max_separated_error * 1e3));
  RecordProperty("contained_pairs", static_cast<int>(c.contained));
  RecordProperty("fcl_ms_per_pose", std::to_string(c.fcl_seconds * 1e3 / c.configurations));
  RecordProperty("ours_ms_per_pose", std::to_string(c.our_seconds * 1e3 / c.configurations));
  EXPECT_GT(c.fcl_contacts, 1000);  // DG-5F poses collide a lot: the figures mean something
  EXPECT_GT(c.separated_near, 1000);
  EXPECT_GE(c.precision(), 0.95) << "worst false contact: " << c.worst_false_contact;
  EXPECT_GE(c.recall(), 0.95) << "worst missed contact: " << c.worst_missed_contact;
  EXPECT_LE(c.max_separated_error, 0.5e-3) << "worst: " << c.worst_separated;
}

TEST(SelfCollisionFcl, PenetrationDepthsMatchFclGjkEpaOnTheSamePieces) {
  EGOTWIN_REQUIRE_VENDOR();
  // The pieces alone (no settling on the meshes): their GJK/EPA against FCL's.
  SelfCollisionOptions pieces_only;
  pieces_only.exact_meshes = false;
  const SelfCollision sc(vendorHand(), pieces_only);
  const test::FclPieces pieces = test::fclPieces(sc);
  const auto qs = test::dg5fConfigurations(vendorHand(), 40, 7);
  KinematicsData data(sc.model());
  std::vector<LinkPairDistance> close;
  int penetrating = 0, separated = 0;
  double worst_depth = 0, worst_gap = 0;
  for (const auto& q : qs) {
    forwardKinematics(sc.model(), q, data);
    sc.closePairs(data, sc.pairs(), 0.005, close);
    for (const auto& d : close) {
      const double theirs = test::fclPieceDistance(pieces, data, d.link_a, d.link_b);
      const double error = std::abs(d.distance - theirs);
      if (d.distance < 0) {
        ++penetrating;
        worst_depth = std::max(worst_depth, error);
      } else {
        ++separated;
        worst_gap = std::max(worst_gap, error);
      }
      // libccd's GJK misjudges polytopes within ~10 um of touching (an
      // exact separating-axis test and Bullet side with ours there).
      const double tolerance = std::abs(theirs) < 2e-5 ? 2e-5 : 2e-6;
      ASSERT_NEAR(d.distance, theirs, tolerance) << sc.model().link_name[d.link_a] << " / "
                                                 << sc.model().link_name[d.link_b];
      // The nearest points are on the pieces and as far apart as the distance.
      EXPECT_NEAR((d.p_a - d.p_b).norm(), std::abs(d.distance), 1e-6);
    }
  }
  RecordProperty("penetrating_pairs", penetrating);
  RecordProperty("worst_depth_difference_um", std::to_string(worst_depth * 1e6));
  RecordProperty("worst_distance_difference_um", std::to_string(worst_gap * 1e6));
  EXPECT_GT(penetrating, 200);
  EXPECT_GT(separated, 20);
}

TEST(SelfCollisionFcl, OpenHandAtZeroHasNoContacts) {
  EGOTWIN_REQUIRE_VENDOR();
  const auto model = vendorHand();
  const SelfCollision& sc = vendorGeometry();
  KinematicsData data(*model);
  forwardKinematics(*model, Eigen::VectorXd::Zero(model->nq), data);
  for (const auto& d : sc.closePairs(data, 0))
    ADD_FAILURE() << model->link_name[d.link_a] << " touches " << model->link_name[d.link_b] << " ("
                  << d.distance * 1e3 << " mm) at q = 0";
  // FCL on the meshes agrees: nothing touches.
  const auto c = test::compareWithFcl(sc, {Eigen::VectorXd::Zero(model->nq)});
  EXPECT_EQ(c.fcl_contacts, 0);
  // One hull per mesh is not enough: the base's and palm's hulls swallow the thumb.
  SelfCollisionOptions hulls;
  hulls.decompose_meshes = false;
  const SelfCollision plain(model, hulls);
  std::set<std::string> touching;
  for (const auto& d : plain.closePairs(data, 0)) touching.insert(model->link_name[d.link_a] + "/" + model->link_name[d.link_b]);
  EXPECT_TRUE(touching.count("rl_dg_palm/rl_dg_1_2") || touching.count("rl_dg_base/rl_dg_1_2") ||
              touching.count("rl_dg_palm/rl_dg_1_3") || touching.count("rl_dg_base/rl_dg_1_1"))
      << ::testing::PrintToString(touching);
}

TEST(SelfCollisionFcl, EmbeddedPiecesMatchFclShapes) {
  // The embedded models' convex pieces (fcl::Convex): our GJK/EPA against
  // FCL's libccd. Apart to 1 um; where either side finds an overlap, to
  // 0.1 mm: libccd's signed distance of touching convex pairs differs from
  // ours by tens of micrometres there (54 um at most in this test).
  const auto model = test::preset("r1pro_tesollo");
  const SelfCollision sc(model);
  const test::FclPieces pieces = test::fclPieces(sc);
  std::mt19937 rng(11);
  KinematicsData data(*model);
  std::vector<LinkPairDistance> close;
  int penetrating = 0, compared = 0;
  for (int k = 0; k < 40; ++k) {
    forwardKinematics(*model, test::randomConfiguration(*model, rng, 0.1), data);
    sc.closePairs(data, sc.pairs(), 0.01, close);
    for (const auto& d : close) {
      const double theirs = test::fclPieceDistance(pieces, data, d.link_a, d.link_b);
      if (std::isnan(theirs)) continue;  // FCL has no exact depth for this overlap
      const double tolerance = d.distance < 0 || theirs < 0 ? 1e-4 : 1e-6;
      ASSERT_NEAR(d.distance, theirs, tolerance) << model->link_name[d.link_a] << " / " << model->link_name[d.link_b];
      penetrating += d.distance < 0;
      ++compared;
    }
  }
  RecordProperty("compared", compared);
  RecordProperty("penetrating", penetrating);
  EXPECT_GT(compared, 200);
  EXPECT_GT(penetrating, 20);
}

// An L-shaped prism (two 40 x 10 x 10 mm bars meeting at a corner) as an
// ASCII STL, outward faces: concave, so its one hull fills the notch
// between the bars while its decomposition follows them.
std::string lPrismStl() {
  const double h = 0.01;
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {0.04, 0}, {0.04, 0.01}, {0.01, 0.01}, {0.01, 0.04}, {0, 0.04}};
  std::ostringstream s;
  s.precision(17);
  auto facet = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    s << "facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n outer loop\n";
    for (const Eigen::Vector3d& v : {a, b, c}) s << "  vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    s << " endloop\nendfacet\n";
  };
  auto at = [&](int i, double z) { return Eigen::Vector3d(p[i % 6].x(), p[i % 6].y(), z); };
  s << "solid l\n";
  for (int k = 1; k + 1 < 6; ++k) {  // the L is star-shaped from its corner 0: fans
    facet(at(0, 0), at(k + 1, 0), at(k, 0));
    facet(at(0, h), at(k, h), at(k + 1, h));
  }
  for (int i = 0; i < 6; ++i) {
    facet(at(i, 0), at(i + 1, 0), at(i + 1, h));
    facet(at(i, 0), at(i + 1, h), at(i, h));
  }
  s << "endsolid l\n";
  return s.str();
}

// FCL's shape for a URDF primitive, from the file's geometry (not from
// SelfCollision's pieces).
test::FclGeometry fclPrimitive(const Geometry& g) {
  if (g.kind == GeometryKind::kSphere) return std::make_shared<fcl::Sphered>(g.size.x());
  return std::make_shared<fcl::Boxd>(g.size);
}

// The decomposition option changes the meshes' pieces and nothing else:
// on a robot of an L-shaped mesh, a sphere and a box, each on its own
// prismatic joint, both settings give the sphere-box pair exactly FCL's
// answer on the URDF's shapes; with the decomposition the mesh pairs
// follow FCL on the exact mesh, while the mesh's one hull reports the
// sphere in the L's notch as touching it. (The sphere sticks out of the
// L's top face, so it is never wholly inside, where FCL's surface test
// would call it apart.)
TEST(SelfCollisionFcl, DecompositionOnlyTouchesMeshes) {
  test::TempDir dir;
  const std::string stl = dir.write("l.stl", lPrismStl());
  const std::string urdf = R"(<robot name="probe">
    <link name="base"/>
    <link name="l"><collision><geometry><mesh filename=")" + stl + R"("/></geometry></collision></link>
    <link name="ball"><collision><geometry><sphere radius="0.004"/></geometry></collision></link>
    <link name="block"><collision><geometry><box size="0.01 0.012 0.008"/></geometry></collision></link>
    <joint name="jl" type="prismatic"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/>
      <limit lower="-0.001" upper="0.001" effort="1" velocity="1"/></joint>
    <joint name="jball" type="prismatic"><parent link="base"/><child link="ball"/><axis xyz="1 0 0"/>
      <origin xyz="0.02 0.02 0.008"/><limit lower="-0.03" upper="0.03" effort="1" velocity="1"/></joint>
    <joint name="jblock" type="prismatic"><parent link="base"/><child link="block"/><axis xyz="0 1 0"/>
      <origin xyz="0.045 0.05 0.005" rpy="0 0 0.3"/><limit lower="-0.04" upper="-0.02" effort="1" velocity="1"/></joint>
  </robot>)";
  const auto model = compile(parseUrdf(urdf, (dir.path() / "probe.urdf").string(), {}));
  const int l = model->linkIndex("l"), ball = model->linkIndex("ball"), block = model->linkIndex("block");
  const test::FclMesh mesh = test::fclLinkMesh(*model, l);
  const test::FclGeometry sphere = fclPrimitive(model->link_collisions[ball].at(0));
  const test::FclGeometry box = fclPrimitive(model->link_collisions[block].at(0));
  const SelfCollisionOptions tolerance_source;
  const double tolerance = tolerance_source.decomposition.tolerance;  // m, how far pieces may stand off

  // FCL's signed distance of two links: the distance apart, else minus the
  // contact's depth where FCL gives it exactly (sphere-box), -0 otherwise.
  auto fclDistance = [&](const fcl::CollisionGeometryd* a, const Eigen::Isometry3d& Xa,
                         const fcl::CollisionGeometryd* b, const Eigen::Isometry3d& Xb, bool depth) {
    fcl::CollisionRequestd request;
    request.enable_contact = depth;
    fcl::CollisionResultd contact;
    fcl::collide(a, test::fclTransform(Xa), b, test::fclTransform(Xb), request, contact);
    if (contact.isCollision()) return depth ? -contact.getContact(0).penetration_depth : -0.0;
    fcl::DistanceResultd result;
    fcl::distance(a, test::fclTransform(Xa), b, test::fclTransform(Xb), fcl::DistanceRequestd(), result);
    return result.min_distance;
  };

  std::mt19937 rng(5);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 200; ++k) qs.push_back(test::randomConfiguration(*model, rng));
  int primitive_contacts = 0, primitive_apart = 0, notch = 0, mesh_compared = 0;
  for (const bool decompose : {true, false}) {
    SelfCollisionOptions options;
    options.decompose_meshes = decompose;
    options.disk_cache = false;
    const SelfCollision sc(model, options);
    ASSERT_EQ(sc.pairs().size(), 3u);
    EXPECT_EQ(sc.buildStats().meshes, 1);
    EXPECT_EQ(sc.buildStats().decomposed, decompose ? 1 : 0);
    KinematicsData data(*model);
    for (const Eigen::VectorXd& q : qs) {
      forwardKinematics(*model, q, data);
      const auto& X = data.X_WL;
      // The primitives: the same answer as FCL whatever the option.
      const double theirs = fclDistance(sphere.get(), X[ball], box.get(), X[block], true);
      ASSERT_NEAR(sc.distance(data, ball, block).distance, theirs, 1e-9) << "decompose " << decompose;
      if (decompose) (theirs < 0 ? primitive_contacts : primitive_apart) += 1;
      // The mesh: with its decomposition, FCL's answer on the exact mesh
      // to within the pieces' tolerance.
      for (const auto& [link, shape] : {std::pair{ball, sphere}, std::pair{block, box}}) {
        const double exact = fclDistance(mesh.get(), X[l], shape.get(), X[link], false);
        const double ours = sc.distance(data, l, link).distance;
        if (decompose) {
          ++mesh_compared;
          if (exact > 0) EXPECT_NEAR(ours, exact, tolerance + 1e-9) << "link " << model->link_name[link] << " q " << q.transpose();
          else EXPECT_LT(ours, tolerance) << "link " << model->link_name[link];
        } else if (link == ball && exact > 0.003 && ours < 0) {
          ++notch;  // apart from the L by millimetres, inside its hull
        }
      }
    }
  }
  RecordProperty("primitive_contacts", primitive_contacts);
  RecordProperty("notch_configurations", notch);
  EXPECT_GT(primitive_contacts, 10);
  EXPECT_GT(primitive_apart, 10);
  EXPECT_EQ(mesh_compared, 400);
  EXPECT_GT(notch, 10) << "the L's one hull should swallow the sphere in its notch";
}

TEST(SelfCollisionFcl, DecompositionCacheIsReadBackAndSurvivesCorruption) {
  EGOTWIN_REQUIRE_VENDOR();
  const auto model = vendorHand();
  const auto& mesh = *model->link_collisions[model->linkIndex("rl_dg_2_4")].at(0).mesh;
  test::TempDir dir;
  const ConvexDecompositionOptions options;
  bool hit = true;
  const ConvexDecomposition first = cachedDecomposition(mesh, options, dir.path().string(), &hit);
  EXPECT_FALSE(hit);
  ASSERT_GT(first.pieces.size(), 1u);
  const std::string path = decompositionCachePath(mesh, options, dir.path().string());
  ASSERT_TRUE(std::filesystem::exists(path));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "no temporary files left behind";

  auto same = [&](const ConvexDecomposition& d) {
    ASSERT_EQ(d.pieces.size(), first.pieces.size());
    for (std::size_t i = 0; i < d.pieces.size(); ++i) {
      ASSERT_EQ(d.pieces[i].vertices.size(), first.pieces[i].vertices.size());
      for (std::size_t k = 0; k < d.pieces[i].vertices.size(); ++k)
        EXPECT_EQ(d.pieces[i].vertices[k], first.pieces[i].vertices[k]);
    }
  };
  const ConvexDecomposition second = cachedDecomposition(mesh, options, dir.path().string(), &hit);
  EXPECT_TRUE(hit);
  same(second);

  // Other options: another entry.
  ConvexDecompositionOptions fewer;
  fewer.max_pieces = 2;
  EXPECT_NE(decompositionCachePath(mesh, fewer, dir.path().string()), path);

  // A flipped byte or a cut-off file is ignored and rebuilt.
  for (int damage = 0; damage < 2; ++damage) {
    std::string bytes;
    {
      std::ifstream in(path, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    if (damage == 0) bytes[bytes.size() / 2] ^= 0x40;
    else bytes.resize(bytes.size() / 3);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    const ConvexDecomposition again = cachedDecomposition(mesh, options, dir.path().string(), &hit);
    EXPECT_FALSE(hit) << "damage " << damage;
    same(again);
    cachedDecomposition(mesh, options, dir.path().string(), &hit);
    EXPECT_TRUE(hit) << "rewritten after damage " << damage;
  }

  // SelfCollision keeps and reads its meshes' entries in the folder it is given.
  const std::string stl = test::vendorFile(
      "tesollo_dg5f/dg5f_description/meshes/dg5f_right/collision/rl_dg_2_4_c.STL");
  const std::string urdf = R"(<robot name="probe">
    <link name="a"><collision><geometry><mesh filename=")" + stl + R"("/></geometry></collision></link>
    <link name="b"><collision><origin xyz="0 0.03 0"/><geometry><mesh filename=")" + stl + R"("/></geometry></collision></link>
    <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  </robot>)";
  const auto probe = compile(parseUrdf(urdf, (dir.path() / "probe.urdf").string(), {}));
  SelfCollisionOptions in_dir;
  in_dir.cache_dir = dir.path().string();
  const SelfCollision sc(probe, in_dir);
  EXPECT_EQ(sc.buildStats().meshes, 1);
  EXPECT_EQ(sc.buildStats().from_cache, 1);
  EXPECT_EQ(sc.pieces(0).size(), first.pieces.size());
  in_dir.decomposition.max_pieces = 3;
  const SelfCollision other(probe, in_dir);
  EXPECT_EQ(other.buildStats().decomposed, 1);
  EXPECT_LE(other.pieces(0).size(), 3u);
}

}  // namespace
}  // namespace egotwin::twin
