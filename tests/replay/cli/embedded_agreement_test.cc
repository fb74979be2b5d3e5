// The embedded models collide like the vendor meshes they were derived
// from: each bundled log audited with the paper's mapping on both
// (`--model-source embedded` and `vendor`, as a user runs them), the pairs
// in contact frame by frame compared (docs/models.md).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin {
namespace {

struct Contacts {
  std::set<std::pair<int, std::string>> pair_frames;  // (frame, "a/b")
  std::set<int> frames;
};

// frames.csv's `pairs` column (the last), frame by frame.
Contacts readFrames(const std::string& path) {
  Contacts c;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.substr(line.rfind(',') + 1), "pairs") << path;
  while (std::getline(in, line)) {
    const int frame = std::stoi(line.substr(0, line.find(',')));
    std::stringstream pairs(line.substr(line.rfind(',') + 1));
    for (std::string pair; std::getline(pairs, pair, ';');) {
      c.pair_frames.emplace(frame, pair);
      c.frames.insert(frame);
    }
  }
  return c;
}

Contacts audit(const std::string& log, const char* source, const test::TempDir& dir) {
  const std::string out = (dir.path() / source).string();
  std::string output;
  const std::string command = "EGOTWIN_MODEL_PATH='" + test::vendorModels() + "' '" + test::egotwinBinary() +
                              "' audit '" + test::assetsDir() + "/logs/" + log + "' --robot r1pro_tesollo" +
                              " --model-source " + source + " --out '" + out + "'";
  EXPECT_EQ(test::run(command, output), 0) << output;
  return readFrames(out + "/frames.csv");
}

TEST(EmbeddedAgreement, PaperMappingAuditsAgreeWithTheVendorMeshesOnEveryBundledLog) {
  EGOTWIN_REQUIRE_VENDOR();
  for (const char* log : {"synthetic_hand_exercise.jsonl", "synthetic_tomato_sorting.jsonl", "synthetic_boxing.jsonl",
                          "synthetic_packaging.jsonl"}) {
    SCOPED_TRACE(log);
    test::TempDir dir;
    const Contacts ours = audit(log, "embedded", dir), theirs = audit(log, "vendor", dir);
    std::size_t both = 0;
    for (const auto& pf : ours.pair_frames) both += theirs.pair_frames.count(pf);
    const double jaccard = double(both) / double(ours.pair_frames.size() + theirs.pair_frames.size() - both);
    ASSERT_GT(theirs.frames.size(), 100u);  // the logs do collide
    EXPECT_GE(jaccard, 0.9);
    EXPECT_LE(std::abs(double(ours.frames.size()) - double(theirs.frames.size())), 0.03 * theirs.frames.size());
    RecordProperty(std::string(log) + "_jaccard", std::to_string(jaccard));
    RecordProperty(std::string(log) + "_frames", std::to_string(ours.frames.size()) + " vs " +
                                                     std::to_string(theirs.frames.size()));
  }
}

}  // namespace
}  // namespace egotwin
