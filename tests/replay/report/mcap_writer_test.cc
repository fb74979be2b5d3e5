// The MCAP container (replay/report/mcap_writer.h) byte by byte where the
// spec fixes the bytes: the magic at both ends, the header first, the
// footer's offsets pointing at the summary; an unclosed file leaves
// nothing. The mcap package reads whole files in McapReadByTheMcapPackage.
#include "replay/report/mcap_writer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/temp_dir.h"

namespace egotwin::replay {
namespace {

std::uint64_t le(const std::string& s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

TEST(McapWriter, MagicHeaderSummaryAndFooterWhereTheSpecPutsThem) {
  test::TempDir dir;
  const std::string path = (dir.path() / "a.mcap").string();
  {
    McapWriter w(path);
    const auto schema = w.addSchema("s", "jsonschema", "{}");
    const auto a = w.addChannel("/a", schema, "json"), b = w.addChannel("/b", schema, "json");
    w.write(a, 5, "{\"x\":1}");
    w.write(b, 7, "{}");
    w.write(a, 9, "{\"x\":2}");
    EXPECT_FALSE(std::filesystem::exists(path)) << "written under a temporary name";
    w.close();
  }
  std::ifstream in(path, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(s.size(), 16u + 29u);
  EXPECT_EQ(s.substr(0, 8), magic);
  EXPECT_EQ(s.substr(s.size() - 8), magic);
  EXPECT_EQ(s[8], 0x01) << "the header record first";
  // Footer: opcode 0x02, length 20, summary_start, summary_offset_start, crc.
  const std::size_t footer = s.size() - 8 - 29;
  EXPECT_EQ(s[footer], 0x02);
  EXPECT_EQ(le(s, footer + 1, 8), 20u);
  const std::uint64_t summary = le(s, footer + 9, 8), offsets = le(s, footer + 17, 8);
  ASSERT_LT(summary, offsets);
  EXPECT_EQ(s[summary], 0x03) << "the summary starts with the schemas";
  EXPECT_EQ(s[summary - 13], 0x0F) << "right after the data end record (opcode, length 4, crc)";
  EXPECT_EQ(s[offsets], 0x0E) << "summary offsets";
  // Statistics: message count 3 across 2 channels.
  const std::size_t stats = s.find(std::string(1, '\x0B'), summary);
  ASSERT_NE(stats, std::string::npos);
  EXPECT_EQ(le(s, stats + 9, 8), 3u);
  EXPECT_EQ(le(s, stats + 17, 2), 1u) << "schemas";
  EXPECT_EQ(le(s, stats + 19, 4), 2u) << "channels";
  EXPECT_EQ(le(s, stats + 35, 8), 5u) << "first message time";
  EXPECT_EQ(le(s, stats + 43, 8), 9u) << "last message time";
}

TEST(McapWriter, AnUnclosedFileLeavesNothing) {
  test::TempDir dir;
  const std::string path = (dir.path() / "b.mcap").string();
  {
    McapWriter w(path);
    w.addSchema("s", "jsonschema", "{}");
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "no file, no temporary";
}

}  // namespace
}  // namespace egotwin::replay
