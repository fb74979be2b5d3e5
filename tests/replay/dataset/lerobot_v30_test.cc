// replay/dataset/lerobot_v30_writer and video_concat: the file layout rules
// LeRobot v3.0 follows (checked against numbers worked out by hand from its
// rules), and MP4 segments joined without re-encoding, read back by ffprobe
// and ffmpeg, the independent reader here.
#include "replay/dataset/lerobot_v30_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "replay/dataset/lerobot_v30_meta.h"
#include "replay/dataset/video_concat.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin::replay {
namespace {

namespace fs = std::filesystem;
constexpr std::uintmax_t kMiB = 1024 * 1024;

StagedEpisode staged(std::size_t first, std::size_t length, std::uintmax_t data_bytes, std::uintmax_t video_bytes,
                     double seconds) {
  StagedEpisode s;
  s.first_index = first;
  s.length = length;
  s.data_bytes = data_bytes;
  s.video_bytes = {video_bytes};
  s.video_seconds = {seconds};
  return s;
}

TEST(LeRobotV30, ChunkFilesRollOverAtTheChunkSize) {
  EXPECT_EQ(chunkFileStem({0, 0}), "chunk-000/file-000");
  const ChunkFile a = nextChunkFile({0, 998}, 1000);
  EXPECT_EQ(a.chunk, 0u);
  EXPECT_EQ(a.file, 999u);
  const ChunkFile b = nextChunkFile(a, 1000);
  EXPECT_EQ(b.chunk, 1u);
  EXPECT_EQ(b.file, 0u);
  EXPECT_EQ(leRobotV30VideoPath("D", "observation.images.ego", {1, 2}),
            fs::path("D/videos/observation.images.ego/chunk-001/file-002.mp4"));
  EXPECT_EQ(leRobotV30DataPath("D", {0, 3}), fs::path("D/data/chunk-000/file-003.parquet"));
}

TEST(LeRobotV30, FilesFillUpToTheirCapsAsLeRobotFillsThem) {
  LeRobotV30Limits limits;
  limits.data_file_mb = 10;
  limits.video_file_mb = 10;
  limits.chunk_size = 2;
  // Data: 4 MiB per 100 frames. After two episodes the file holds 8 MiB;
  // a third would reach 12 >= 10: a new file. Videos: 6 MiB each; 6 + 6 >= 10,
  // so every episode gets a file of its own, and the third rolls the chunk.
  std::vector<StagedEpisode> eps = {staged(0, 100, 4 * kMiB, 6 * kMiB, 3.3), staged(100, 100, 4 * kMiB, 6 * kMiB, 3.3),
                                    staged(200, 100, 4 * kMiB, 6 * kMiB, 3.3)};
  const auto layout = layOutEpisodes(eps, 1, limits);
  ASSERT_EQ(layout.size(), 3u);
  EXPECT_TRUE((layout[0].data == ChunkFile{0, 0}));
  EXPECT_TRUE((layout[1].data == ChunkFile{0, 0}));
  EXPECT_TRUE((layout[2].data == ChunkFile{0, 1}));
  EXPECT_TRUE((layout[0].videos[0] == ChunkFile{0, 0}));
  EXPECT_TRUE((layout[1].videos[0] == ChunkFile{0, 1}));
  EXPECT_TRUE((layout[2].videos[0] == ChunkFile{1, 0}));
  for (const auto& ep : layout) EXPECT_DOUBLE_EQ(ep.from_timestamp[0], 0.0);  // each opens its file
  EXPECT_EQ(layout[2].from_index, 200u);
  EXPECT_EQ(layout[2].to_index, 300u);

  // Small videos share a file: each episode starts where the one before ends.
  for (auto& e : eps) e.video_bytes = {kMiB};
  const auto shared = layOutEpisodes(eps, 1, limits);
  EXPECT_TRUE((shared[2].videos[0] == ChunkFile{0, 0}));
  EXPECT_DOUBLE_EQ(shared[1].from_timestamp[0], 3.3);
  EXPECT_DOUBLE_EQ(shared[2].from_timestamp[0], 6.6);
  EXPECT_NEAR(shared[2].to_timestamp[0], 9.9, 1e-12);
}

// A 64x48 H.264 test pattern of `frames` frames at 10 fps, a keyframe every 2.
std::string segment(const fs::path& dir, const std::string& name, int frames, int offset) {
  const std::string path = (dir / name).string();
  std::string out;
  const int rc = test::run("ffmpeg -v error -y -f lavfi -i testsrc=size=64x48:rate=10 -vf trim=start_frame=" +
                               std::to_string(offset) + ",setpts=PTS-STARTPTS -frames:v " + std::to_string(frames) +
                               " -c:v libx264 -g 2 -pix_fmt yuv420p -an " + test::shellQuote(path),
                           out);
  EXPECT_EQ(rc, 0) << out;
  return path;
}

std::string decodedFrames(const std::string& path) {
  std::string out;
  EXPECT_EQ(test::run("ffmpeg -v error -i " + test::shellQuote(path) + " -f rawvideo -pix_fmt rgb24 -", out), 0);
  return out;
}

TEST(VideoConcat, SegmentsJoinWithoutReencodingAndInOrder) {
  std::string probe;
  if (test::run("ffmpeg -v error -hide_banner -encoders | grep -q libx264", probe) != 0)
    GTEST_SKIP() << "ffmpeg with libx264 not found";
  test::TempDir dir;
  const auto a = segment(dir.path(), "a.mp4", 7, 0);
  const auto b = segment(dir.path(), "b.mp4", 5, 7);
  const Mp4Info ia = probeMp4(a);
  EXPECT_EQ(ia.frames, 7);
  EXPECT_NEAR(ia.seconds, 0.7, 1e-9);
  EXPECT_EQ(ia.codec, "h264");

  const std::string joined = (dir.path() / "joined.mp4").string();
  concatenateMp4({a, b}, joined);
  const Mp4Info ij = probeMp4(joined);
  EXPECT_EQ(ij.frames, 12);
  EXPECT_NEAR(ij.seconds, 1.2, 1e-9);
  // Stream copy: the decoded frames are those of the parts, in order.
  EXPECT_EQ(decodedFrames(joined), decodedFrames(a) + decodedFrames(b));
  std::string pts;
  ASSERT_EQ(test::run("ffprobe -v error -select_streams v:0 -show_entries frame=pts_time -of csv=p=0 " +
                          test::shellQuote(joined),
                      pts),
            0);
  EXPECT_NE(pts.find("0.700000"), std::string::npos) << pts;  // b's first frame right after a's last

  // The same parts join to the same bytes; nothing is left beside the file.
  const std::string again = (dir.path() / "again.mp4").string();
  concatenateMp4({a, b}, again);
  auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(joined), bytes(again));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 4u);
}

TEST(VideoConcat, UnlikeSegmentsAreRefusedByName) {
  std::string probe;
  if (test::run("ffmpeg -v error -hide_banner -encoders | grep -q libx264", probe) != 0)
    GTEST_SKIP() << "ffmpeg with libx264 not found";
  test::TempDir dir;
  const auto a = segment(dir.path(), "a.mp4", 3, 0);
  const std::string b = (dir.path() / "big.mp4").string();
  std::string out;
  ASSERT_EQ(test::run("ffmpeg -v error -y -f lavfi -i testsrc=size=96x48:rate=10 -frames:v 3 -c:v libx264 "
                      "-pix_fmt yuv420p " + test::shellQuote(b),
                      out),
            0)
      << out;
  try {
    concatenateMp4({a, b}, (dir.path() / "j.mp4").string());
    FAIL() << "joined unlike videos";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("big.mp4"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "j.mp4"));
  EXPECT_THROW(probeMp4((dir.path() / "missing.mp4").string()), std::runtime_error);
}

}  // namespace
}  // namespace egotwin::replay
