// Manifests and shards (replay/dataset/export_manifest.h): what a line
// gives, the errors that name file and line, and that shards cover every
// log once.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

#include "replay/dataset/export_manifest.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin::replay {
namespace {

std::string written(const test::TempDir& dir, const std::string& text) {
  const std::string path = (dir.path() / "manifest.txt").string();
  std::ofstream(path) << text;
  return path;
}

TEST(ExportManifest, ReadsPathsTasksQuotesAndSkipsComments) {
  test::TempDir dir;
  const auto logs = readManifest(written(dir,
                                         "# the session of 3 May\n"
                                         "\n"
                                         "a.jsonl\n"
                                         "  /data/b.hdf5   pick up the cup \t\n"
                                         "\"with space/c.csv\" fold the towel\n"
                                         "\"d e.jsonl\"\r\n"));
  ASSERT_EQ(logs.size(), 4u);
  EXPECT_EQ(logs[0].log, "a.jsonl");
  EXPECT_EQ(logs[0].task, "");
  EXPECT_EQ(logs[0].line, 3u);
  EXPECT_EQ(logs[1].log, "/data/b.hdf5");
  EXPECT_EQ(logs[1].task, "pick up the cup");
  EXPECT_EQ(logs[2].log, "with space/c.csv");
  EXPECT_EQ(logs[2].task, "fold the towel");
  EXPECT_EQ(logs[3].log, "d e.jsonl");
  EXPECT_EQ(logs[3].task, "");
  EXPECT_EQ(logs[3].line, 6u);
}

TEST(ExportManifest, ErrorsNameTheFileAndLine) {
  test::TempDir dir;
  const std::string open_quote = written(dir, "a.jsonl\n\"b.jsonl task\n");
  EXPECT_NE(test::errorOf([&] { readManifest(open_quote); }).find("manifest.txt:2: the quoted log path is not closed"),
            std::string::npos);
  const std::string empty_quote = written(dir, "\"\" task\n");
  EXPECT_NE(test::errorOf([&] { readManifest(empty_quote); }).find(":1: an empty log path"), std::string::npos);
  const std::string glued = written(dir, "\"a.jsonl\"task\n");
  EXPECT_NE(test::errorOf([&] { readManifest(glued); }).find(":1: text right after"), std::string::npos);
  const std::string none = written(dir, "# nothing\n\n");
  EXPECT_NE(test::errorOf([&] { readManifest(none); }).find("names no log"), std::string::npos);
  EXPECT_NE(test::errorOf([&] { readManifest((dir.path() / "absent.txt").string()); }).find("cannot read"),
            std::string::npos);
}

TEST(ExportShard, ParsesIOfNAndRefusesTheRest) {
  const ExportShard s = parseShard("2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  for (const char* bad : {"", "3", "5/5", "1/0", "-1/4", "a/4", "1/4x", "1//4", "1/ 4"})
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
  EXPECT_EQ(shardFolderName(s), "shard-00002-of-00005");
}

// Every log in exactly one shard, in order, runs differing by at most one.
TEST(ExportShard, ShardsCoverEveryLogOnceInOrder) {
  for (std::size_t logs : {0u, 1u, 3u, 4u, 7u, 1000u})
    for (std::size_t n : {1u, 2u, 3u, 4u, 8u, 64u}) {
      std::size_t next = 0, smallest = logs, largest = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const ExportShard s{i, n};
        EXPECT_EQ(s.firstLog(logs), next) << logs << " logs, shard " << i << "/" << n;
        EXPECT_LE(s.firstLog(logs), s.endLog(logs));
        const std::size_t size = s.endLog(logs) - s.firstLog(logs);
        smallest = std::min(smallest, size);
        largest = std::max(largest, size);
        next = s.endLog(logs);
      }
      EXPECT_EQ(next, logs) << logs << " logs in " << n << " shards";
      EXPECT_LE(largest - smallest, 1u) << logs << " logs in " << n << " shards";
    }
}

}  // namespace
}  // namespace egotwin::replay
