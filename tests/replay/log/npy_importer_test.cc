// The npy importer and our NumPy reader on files NumPy itself wrote
// (python3-numpy: np.save, np.savez, np.savez_compressed, fortran order,
// big endian, other dtypes), on bytes written here for the damaged cases,
// and a replay of an imported headset-frame dump whose arm follows the wrist.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "replay/log/importers.h"
#include "replay/log/log_io.h"
#include "replay/log/npy_reader.h"
#include "replay/log/synthetic_operator.h"
#include "tests/support/temp_dir.h"
#include "tests/support/log_test_support.h"
#include "tests/support/test_support.h"

namespace egotwin::replay {
namespace {

using test::anyContains;
using test::contains;
using test::logError;
std::string egotwin(const std::string& args) { return test::egotwinCommand(args); }

namespace fs = std::filesystem;
using twin::HandSide;

bool haveNumpy() {
  std::string out;
  return test::run("/usr/bin/python3 -c 'import numpy' 2>&1", out) == 0;
}

// Keypoints of `frames` frames, distinct and not round in binary.
std::vector<double> sampleValues(int frames) {
  std::vector<double> v;
  for (int f = 0; f < frames; ++f)
    for (int k = 0; k < 21; ++k)
      for (int c = 0; c < 3; ++c) v.push_back(0.01 * k + 0.1 * c + 0.0013 * f + 1.0 / 3.0);
  return v;
}

// Writes `values` as text and has NumPy save them as `statement` says
// (`a` is the (N, 21, 3) float64 array).
void numpySave(const test::TempDir& dir, const std::vector<double>& values, const std::string& statement) {
  std::ostringstream text;
  text.precision(17);
  for (double x : values) text << x << "\n";
  const std::string data = dir.write("values.txt", text.str());
  const std::string script = dir.write("save.py", "import numpy as np\na = np.loadtxt('" + data +
                                                      "').reshape(-1, 21, 3)\n" + statement + "\n");
  std::string out;
  ASSERT_EQ(test::run("cd '" + dir.path().string() + "' && /usr/bin/python3 " + script + " 2>&1", out), 0) << out;
}

TEST(NpyReader, ReadsWhatNumpyWrites) {
  if (!haveNumpy()) GTEST_SKIP() << "python3-numpy is not installed";
  test::TempDir dir;
  const auto values = sampleValues(4);
  numpySave(dir, values,
            "np.save('f8.npy', a)\nnp.save('f4.npy', a.astype(np.float32))\n"
            "np.savez('s.npz', keypoints_3d=a.astype(np.float32), other=np.zeros(2))\n"
            "np.savez_compressed('c.npz', keypoints_3d=a)");
  const auto f8 = npy::readNpy((dir.path() / "f8.npy").string());
  const auto f4 = npy::readNpy((dir.path() / "f4.npy").string());
  const auto s = npy::readNpz((dir.path() / "s.npz").string(), "keypoints_3d");
  const auto c = npy::readNpz((dir.path() / "c.npz").string(), "keypoints_3d");
  EXPECT_EQ(f8.descr, "<f8");
  EXPECT_EQ(f4.descr, "<f4");
  for (const auto* a : {&f8, &f4, &s, &c}) EXPECT_EQ(a->shape, (std::vector<std::size_t>{4, 21, 3}));
  ASSERT_EQ(f8.values.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(f8.values[i], values[i]);
    EXPECT_EQ(c.values[i], values[i]);
    EXPECT_EQ(f4.values[i], static_cast<double>(static_cast<float>(values[i])));
    EXPECT_EQ(s.values[i], static_cast<double>(static_cast<float>(values[i])));
  }
  EXPECT_EQ(npy::npzMembers((dir.path() / "s.npz").string()), (std::vector<std::string>{"keypoints_3d", "other"}));
}

TEST(NpyReader, RefusesWhatItCannotReadNamingTheFile) {
  if (!haveNumpy()) GTEST_SKIP() << "python3-numpy is not installed";
  test::TempDir dir;
  numpySave(dir, sampleValues(3),
            "np.save('fortran.npy', np.asfortranarray(a))\nnp.save('big.npy', a.astype('>f8'))\n"
            "np.save('int.npy', a.astype(np.int32))\nnp.save('good.npy', a)");
  const auto at = [&](const char* name) { return (dir.path() / name).string(); };
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(at("fortran.npy")); }), "fortran_order is True: expected C order"));
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(at("big.npy")); }), "big endian"));
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(at("int.npy")); }), "'<i4' is not float32 or float64"));
  // Truncated: the last 5 bytes cut off.
  std::ifstream in(at("good.npy"), std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = dir.write("cut.npy", good.substr(0, good.size() - 5));
  const std::string e = logError([&] { npy::readNpy(cut); });
  EXPECT_TRUE(contains(e, cut + ": truncated: shape (3, 21, 3) of <f8 needs 1512 data bytes, the file holds 1507")) << e;
  // Bytes of our own: empty, not NumPy, a header cut short, an unknown version, a bad header.
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(dir.write("empty.npy", "")); }), "the file is empty"));
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(dir.write("text.npy", "hello, world\n")); }), "\\x93NUMPY"));
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(dir.write("short.npy", good.substr(0, 40))); }),
                       "truncated: the .npy header needs"));
  std::string v9 = good;
  v9[6] = 9;
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(dir.write("v9.npy", v9)); }), "format version 9.0 is not known"));
  const std::string header = "{'descr': '<f8', 'shape': [3, 21, 3], }";
  std::string bad("\x93NUMPY\x01\x00", 8);
  bad += static_cast<char>(header.size());
  bad += '\0';
  bad += header;
  EXPECT_TRUE(contains(logError([&] { npy::readNpy(dir.write("bad.npy", bad)); }), "not a NumPy .npy header"));
}

TEST(NpyReader, RefusesDamagedArchives) {
  if (!haveNumpy()) GTEST_SKIP() << "python3-numpy is not installed";
  test::TempDir dir;
  numpySave(dir, sampleValues(2), "np.savez('s.npz', keypoints_3d=a)");
  const std::string path = (dir.path() / "s.npz").string();
  EXPECT_TRUE(contains(logError([&] { npy::readNpz(path, "kp"); }), "no array 'kp' (it has: keypoints_3d)"));
  std::ifstream in(path, std::ios::binary);
  const std::string zip((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(logError([&] { npy::readNpz(dir.write("cut.npz", zip.substr(0, zip.size() / 2)), "keypoints_3d"); }),
                       "no end-of-central-directory record"));
  std::string flipped = zip;
  flipped[zip.find("\x93NUMPY") + 200] ^= 0x55;  // a data byte of the stored member
  EXPECT_TRUE(contains(logError([&] { npy::readNpz(dir.write("crc.npz", flipped), "keypoints_3d"); }), "CRC mismatch"));
  EXPECT_TRUE(contains(logError([&] { npy::npzMembers(dir.write("text.npz", std::string(100, 'x'))); }),
                       "not a .npz (zip) archive"));
}

TEST(ImportNpy, KeypointsAtTheFrameRateWithTheStatedFrame) {
  if (!haveNumpy()) GTEST_SKIP() << "python3-numpy is not installed";
  test::TempDir dir;
  auto values = sampleValues(5);
  values[2 * 63 + 7] = NAN;  // frame 2: the hand was not detected
  numpySave(dir, values, "np.savez_compressed('hands.npz', keypoints_3d=a.astype(np.float32), boxes=np.zeros(4))");
  const std::string path = (dir.path() / "hands.npz").string();
  ImportOptions o;
  o.fps = 25;
  o.side = HandSide::kLeft;
  o.array = "keypoints_3d";
  o.frame = "camera";
  LogReadReport report;
  const TeleopLog log = importLog(path, ImportFormat::kNpy, o, &report);
  EXPECT_EQ(log.meta.source, "npy");
  EXPECT_EQ(log.meta.keypoint_frame, "camera");
  ASSERT_EQ(log.keypointsOf(HandSide::kLeft).size(), 4u);
  EXPECT_TRUE(log.keypointsOf(HandSide::kRight).empty());
  EXPECT_TRUE(log.controllerOf(HandSide::kLeft).empty());
  EXPECT_DOUBLE_EQ(log.keypointsOf(HandSide::kLeft)[2].t, 3 / 25.0);  // frame 3, after the gap
  EXPECT_EQ(log.keypointsOf(HandSide::kLeft)[2].points[20][1], static_cast<double>(static_cast<float>(values[3 * 63 + 61])));
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_TRUE(contains(report.warnings[0], "1 of 5 frames have a non-finite keypoint")) << report.warnings[0];
  const auto assumed = statedAssumptions(log.meta);
  ASSERT_EQ(assumed.size(), 4u);
  EXPECT_TRUE(contains(log.meta.extra.at("assumed.frames"), "camera frame, OpenCV axes"));
  // Without --array the archive's two members are listed; without --fps it asks for one.
  o.array.clear();
  EXPECT_TRUE(contains(logError([&] { importLog(path, ImportFormat::kNpy, o); }), "keypoints_3d, boxes): name one with --array"));
  o.array = "boxes";
  EXPECT_TRUE(contains(logError([&] { importLog(path, ImportFormat::kNpy, o); }), "shape (4,): expected (N, 21, 3)"));
  o.array = "keypoints_3d";
  o.fps = 0;
  EXPECT_TRUE(contains(logError([&] { importLog(path, ImportFormat::kNpy, o); }), "pass its frame rate (--fps)"));
  o.fps = 25;
  o.frame = "elbow";
  EXPECT_THROW(importLog(path, ImportFormat::kNpy, o), std::invalid_argument);
}

// A dump in the headset frame places the arm: import, inspect, then a replay
// whose right arm follows the wrist.
TEST(ImportNpy, AHeadsetFrameDumpReplaysWithTheArmFollowing) {
  if (!haveNumpy()) GTEST_SKIP() << "python3-numpy is not installed";
  SynthOptions so;
  so.keypoints = true;
  so.duration_s = 3;
  so.dropout_rate = 0;
  const TeleopLog synth = synthesizeLog(so);
  std::vector<double> values;
  for (const KeypointSample& k : synth.keypointsOf(HandSide::kRight))
    for (const auto& p : k.points)
      for (int c = 0; c < 3; ++c) values.push_back(p[c]);
  test::TempDir dir;
  numpySave(dir, values, "np.save('take_R.npy', a.astype(np.float32))");
  const std::string path = (dir.path() / "take_R.npy").string();
  const std::string native = (dir.path() / "take.jsonl").string();
  std::string out;
  ASSERT_EQ(test::run(egotwin("import " + path + " --fps 100 --frame headset --out " + native), out), 0) << out;
  EXPECT_TRUE(contains(out, "assumed frames: keypoints in the headset frame")) << out;
  const TeleopLog log = readLog(native);
  EXPECT_EQ(log.meta.keypoint_frame, "headset");
  EXPECT_EQ(log.controllerOf(HandSide::kRight).size(), log.keypointsOf(HandSide::kRight).size());
  ASSERT_EQ(test::run(egotwin("inspect-log " + path + " --fps 100 --frame headset"), out), 0) << out;
  EXPECT_TRUE(contains(out, "npy")) << out;
  auto s = test::replayAndAudit(native, dir.path());
  ASSERT_TRUE(s.is_object());
  EXPECT_GT(s["sides"]["right"]["arm_frames"].get<int>(), 250);
  EXPECT_GE(s["sides"]["right"]["ik_success"].get<double>(), 0.9);
  // A failed import leaves no log behind.
  const std::string bad = dir.write("bad_R.npy", "\x93NUMPY");
  EXPECT_NE(test::run(egotwin("import " + bad + " --fps 30 --out " + (dir.path() / "bad.jsonl").string()), out), 0);
  EXPECT_TRUE(contains(out, bad)) << out;
  EXPECT_FALSE(fs::exists(dir.path() / "bad.jsonl"));
}

}  // namespace
}  // namespace egotwin::replay
