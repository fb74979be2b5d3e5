// The egotwin command line, run as a user runs it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin {
namespace {

std::string egotwin(const std::string& args) {
  return "EGOTWIN_MODEL_PATH='" + test::vendorModels() + "' '" + test::egotwinBinary() + "' " + args;
}

TEST(Cli, HelpListsTheCommands) {
  std::string out;
  ASSERT_EQ(test::run(egotwin("--help"), out), 0) << out;
  EXPECT_NE(out.find("inspect"), std::string::npos);
  EXPECT_NE(out.find("demo"), std::string::npos);
  EXPECT_NE(test::run(egotwin("no-such-command"), out), 0);
}

TEST(Cli, InspectUrdfJson) {
  EGOTWIN_REQUIRE_VENDOR();
  std::string out;
  const auto urdf = test::vendorFile("galaxea_r1pro/r1pro_placeholder_base.urdf");
  ASSERT_EQ(test::run(egotwin("inspect --json --urdf '" + urdf + "'"), out), 0) << out;
  const auto r = nlohmann::json::parse(out);
  EXPECT_EQ(r["joints"].size(), 35u);
  EXPECT_EQ(r["counts"]["revolute"], 21);
  for (const char* key : {"name", "type", "parent", "child", "axis", "lower", "upper", "mimic"})
    EXPECT_TRUE(r["joints"][0].contains(key)) << key;
  EXPECT_TRUE(r["links"][0].contains("name"));
  EXPECT_GE(r["sources"].size(), 30u);
  // Continuous wheel joints have no limits; JSON says null.
  for (const auto& j : r["joints"])
    if (j["type"] == "continuous") {
      EXPECT_TRUE(j["lower"].is_null());
    }
}

TEST(Cli, InspectInspireMimic) {
  EGOTWIN_REQUIRE_VENDOR();
  std::string out;
  const auto urdf = test::vendorFile("inspire_rh56_unitree/inspire_hand_right.urdf");
  ASSERT_EQ(test::run(egotwin("inspect --json --urdf '" + urdf + "'"), out), 0) << out;
  const auto r = nlohmann::json::parse(out);
  int revolute = 0, mimic = 0;
  for (const auto& j : r["joints"]) {
    revolute += j["type"] == "revolute";
    if (!j["mimic"].is_null()) {
      ++mimic;
      EXPECT_TRUE(j["mimic"].contains("multiplier"));
    }
  }
  EXPECT_EQ(revolute, 12);
  EXPECT_EQ(mimic, 6);
}

TEST(Cli, InspectPresetJson) {
    std::string out;
  ASSERT_EQ(test::run(egotwin("inspect --json --robot r1pro_tesollo"), out), 0) << out;
  const auto r = nlohmann::json::parse(out);
  EXPECT_EQ(r["groups"]["torso"], 4);
  EXPECT_EQ(r["groups"]["left_arm"], 7);
  EXPECT_EQ(r["groups"]["right_hand"], 20);
  ASSERT_EQ(r["cameras"].size(), 3u);
  EXPECT_EQ(r["cameras"][1]["model"], "fisheye");
}

TEST(Cli, MissingMeshFailsClearlyUnlessAllowed) {
  EGOTWIN_REQUIRE_VENDOR();
  std::string out;
  const auto urdf = test::vendorFile("galaxea_r1pro/r1pro.urdf");
  EXPECT_EQ(test::run(egotwin("inspect --urdf '" + urdf + "'"), out), 1);
  EXPECT_NE(out.find("meshes/base_link.STL"), std::string::npos) << out;
  EXPECT_NE(out.find("link 'base_link'"), std::string::npos) << out;
  ASSERT_EQ(test::run(egotwin("inspect --json --allow-missing-meshes --urdf '" + urdf + "'"), out), 0) << out;
  const auto r = nlohmann::json::parse(out);
  EXPECT_EQ(r["joints"].size(), 35u);
  EXPECT_EQ(r["warnings"].size(), 2u);
}

TEST(Cli, UnknownPresetIsAnError) {
  std::string out;
  EXPECT_EQ(test::run(egotwin("inspect --robot r1pro_nothing"), out), 1);
  EXPECT_NE(out.find("presets are"), std::string::npos) << out;
}

TEST(Cli, AssetsFromTheEnvironment) {
    test::TempDir dir;
  std::filesystem::copy(test::assetsDir(), dir.path(), std::filesystem::copy_options::recursive);
  std::string out;
  ASSERT_EQ(test::run("EGOTWIN_ASSETS='" + dir.path().string() + "' " + egotwin("inspect --robot r1pro_inspire"), out), 0) << out;
  EXPECT_NE(test::run("EGOTWIN_ASSETS='" + (dir.path() / "none").string() + "' " + egotwin("inspect --robot r1pro_inspire"), out), 0);
  EXPECT_NE(out.find("EGOTWIN_ASSETS"), std::string::npos) << out;
}

TEST(Cli, DemoWritesUnderOut) {
    test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::run(egotwin("demo --out '" + dir.path().string() + "'"), out), 0) << out;
  for (const char* preset : {"r1pro_tesollo", "r1pro_inspire"}) {
    const auto file = dir.path() / (std::string(preset) + ".inspect.json");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
  }
  EXPECT_NE(out.find("robot r1pro_inspire"), std::string::npos);
}

// The embedded models need nothing outside assets/; the vendor ones need the
// model path, and say which package is missing without it.
TEST(Cli, EmbeddedModelsNeedNoModelPath) {
  test::TempDir dir;
  const std::string bare = "env -u EGOTWIN_MODEL_PATH -u ROS_PACKAGE_PATH '" + test::egotwinBinary() + "' ";
  std::string out;
  ASSERT_EQ(test::run(bare + "demo --out '" + dir.path().string() + "'", out), 0) << out;
  EXPECT_NE(test::run(bare + "inspect --robot r1pro_tesollo --model-source vendor", out), 0);
  EXPECT_NE(out.find("galaxea_r1pro"), std::string::npos) << out;
  EXPECT_NE(test::run(bare + "inspect --robot r1pro_tesollo --model-source factory", out), 0);
  EXPECT_NE(out.find("embedded"), std::string::npos) << out;
}

TEST(Cli, VendorModelSource) {
  EGOTWIN_REQUIRE_VENDOR();
  std::string out;
  ASSERT_EQ(test::run(egotwin("inspect --json --robot r1pro_inspire --model-source vendor"), out), 0) << out;
  const auto r = nlohmann::json::parse(out);
  bool vendor_file = false;
  for (const auto& s : r["sources"])
    vendor_file |= s.get<std::string>().find("inspire_hand_left.urdf") != std::string::npos &&
                   s.get<std::string>().find("assets/models") == std::string::npos;
  EXPECT_TRUE(vendor_file) << out;
  EXPECT_EQ(r["groups"]["left_hand"], 12);
}

TEST(Cli, MapOneSampleAsJson) {
  std::string out;
  const std::string values = "-20,30,25,15,5,40,35,20,-3,45,40,20,-6,50,45,25,-12,60,30,15";
  ASSERT_EQ(test::run(egotwin("map --mapping manus_dg5f_egopi --side right --json --values " + values), out), 0)
      << out;
  const auto r = nlohmann::json::parse(out);
  EXPECT_EQ(r["mapping"], "manus_dg5f_egopi");
  EXPECT_EQ(r["side"], "right");
  ASSERT_EQ(r["joints"].size(), 20u);
  EXPECT_EQ(r["joints"][0]["name"], "rj_dg_1_1");
  // (38.5 - 30) * 0.7 deg, inside its limits.
  EXPECT_NEAR(r["joints"][0]["value"].get<double>(), 5.95 * M_PI / 180, 1e-12);
  EXPECT_FALSE(r["joints"][0]["clamped"].get<bool>());
  // The curled-pinky branch: |-12| * 2 = 24 deg.
  EXPECT_EQ(r["joints"][16]["name"], "rj_dg_5_1");
  EXPECT_NEAR(r["joints"][16]["unclamped"].get<double>(), 24 * M_PI / 180, 1e-12);
  for (const auto& j : r["joints"])
    for (const char* key : {"name", "value", "unclamped", "clamped"}) EXPECT_TRUE(j.contains(key)) << key;

  // Inspire: six actuators and their mimic followers, in robot joint order.
  ASSERT_EQ(test::run(egotwin("map --mapping manus_inspire --side left --json --values " + values), out), 0)
      << out;
  const auto inspire = nlohmann::json::parse(out);
  EXPECT_EQ(inspire["joints"].size(), 12u);
  int followers = 0;
  for (const auto& j : inspire["joints"]) followers += j.contains("follows");
  EXPECT_EQ(followers, 6);
}

TEST(Cli, MapClampsAndSaysSo) {
  std::string out;
  // Tesollo's map: a thumb CMC stretch of -40 deg puts 1_1 past its stop.
  const std::string values = "-20,-40,25,15,5,40,35,20,-3,45,40,20,-6,50,45,25,-12,60,30,15";
  ASSERT_EQ(test::run(egotwin("map --mapping manus_dg5f_tesollo --side right --values " + values), out), 0) << out;
  EXPECT_NE(out.find("clamped from"), std::string::npos) << out;
}

TEST(Cli, MapBadInputIsAClearError) {
  std::string out;
  const std::string nineteen = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
  EXPECT_NE(test::run(egotwin("map --mapping manus_dg5f_egopi --side right --values " + nineteen), out), 0);
  EXPECT_NE(out.find("expected 20 values, got 19"), std::string::npos) << out;
  EXPECT_NE(out.find("IndexSpread"), std::string::npos) << out;
  const std::string glitch = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,250";
  EXPECT_NE(test::run(egotwin("map --mapping manus_dg5f_egopi --side right --values " + glitch), out), 0);
  EXPECT_NE(out.find("input 19"), std::string::npos) << out;
  const std::string zeros = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
  EXPECT_NE(test::run(egotwin("map --mapping no_such_map --side right --values " + zeros), out), 0);
  EXPECT_NE(out.find("manus_dg5f_egopi"), std::string::npos) << out;  // the presets are listed
  EXPECT_NE(test::run(egotwin("map --mapping manus_dg5f_egopi --side middle --values " + zeros), out), 0);
  // A DG-5F map on the Inspire robot names the joints it does have.
  EXPECT_NE(test::run(egotwin("map --mapping manus_dg5f_egopi --robot r1pro_inspire --side right --values " + zeros),
                      out),
            0);
  EXPECT_NE(out.find("has no movable joint 'rj_dg_1_1'"), std::string::npos) << out;
}


// Bad option values are refused before any work, naming the flag and what it
// allows: the same checks as the server's jobs (replay/commands/options.h).
TEST(Cli, BadOptionValuesNameTheFlag) {
  const std::string log = test::assetsDir() + "/logs/synthetic_hand_exercise.jsonl";
  const test::TempDir dir;
  const std::string out = " --out '" + (dir.path() / "out").string() + "'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render '" + log + "' --overlay foo", "--overlay: 'foo' is not one of skeleton, none"},
      {"export '" + log + "' --format rosbag", "--format: 'rosbag' is not one of lerobot, lerobot-v2.1, aloha"},
      {"replay '" + log + "' --hands three", "--hands: 'three' is not one of left, right, both"},
      {"replay '" + log + "' --model-source cloud", "--model-source: 'cloud' is not one of embedded, vendor"},
      {"replay '" + log + "' --rate 5000", "--rate: expected 0 < rate <= 1000"},
      {"replay '" + log + "' --solver-iterations 0", "--solver-iterations: expected 1 <= solver_iterations"},
      {"render '" + log + "' --lod 2", "--lod: expected 0.01 <= lod <= 1"},
      {"render '" + log + "' --every 0", "--every: expected a positive integer"},
      {"export '" + log + "' --fps 500", "--fps: expected 0 < fps <= the replay rate"},
      {"export '" + log + "' --fps 7.5", "--fps: expected a whole number of frames per second, got 7.5"},
      {"export '" + log + "' --video-codec mpeg4", "--video-codec: 'mpeg4' is not one of auto, av1, h264"},
      {"render '" + log + "' --video-codec vp9", "--video-codec: 'vp9' is not one of auto, av1, h264"},
  };
  for (const auto& [args, expect] : cases) {
    std::string text;
    EXPECT_NE(test::run(egotwin(args + out), text), 0) << args;
    EXPECT_NE(text.find(expect), std::string::npos) << args << ": " << text;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace egotwin
