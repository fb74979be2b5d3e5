// replay/dataset/video_writer: MP4s as LeRobot encodes them, checked by
// Debian's ffprobe and ffmpeg (independent of the writer's libraries' use):
// the codec asked for, yuv420p, a keyframe every 2nd frame (decoder and
// container), pts k / fps, the
// frames decoded back within the codec's loss, the same bytes on a rerun;
// a file that appears only when finished and nothing left behind otherwise;
// clear errors for an encoder FFmpeg lacks and for frames of another size.
#include "replay/dataset/video_writer.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin::replay {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Frame k of a smooth test clip: a red ramp to the right, a blue ramp
// downwards, green rising by 12 levels a frame (so each frame differs from
// its neighbours), and a soft bright disc moving right by 3 px a frame.
render::Image clipFrame(int width, int height, int k) {
  render::Image im;
  im.width = width;
  im.height = height;
  im.data.resize(std::size_t(width) * height * 3);
  const double cx = 10 + 3.0 * k, cy = height / 2.0, radius = height / 5.0;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      std::uint8_t* p = &im.data[(std::size_t(v) * width + u) * 3];
      const double d = std::hypot(u - cx, v - cy) / radius;
      const double disc = d < 1 ? 0.5 * (1 + std::cos(M_PI * d)) : 0.0;  // smooth, no hard edge
      p[0] = static_cast<std::uint8_t>(std::lround(30 + 190.0 * u / (width - 1) + 30 * disc));
      p[1] = static_cast<std::uint8_t>(std::lround(std::min(250.0, 20.0 + 12 * k + 60 * disc)));
      p[2] = static_cast<std::uint8_t>(std::lround(40 + 150.0 * v / (height - 1)));
    }
  return im;
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

json ffprobe(const std::string& args, const fs::path& video) {
  std::string out;
  EXPECT_EQ(test::run("ffprobe -v error " + args + " -of json " + quote(video), out), 0) << out;
  return json::parse(out.substr(out.find('{')));
}

// Every frame of `video` as rgb24, decoded by the ffmpeg program.
std::vector<std::string> decodeRgb(const fs::path& video, int width, int height) {
  const fs::path raw = video.string() + ".rgb";
  std::string out;
  EXPECT_EQ(test::run("ffmpeg -v error -y -i " + quote(video) + " -f rawvideo -pix_fmt rgb24 " + quote(raw), out), 0)
      << out;
  const std::string bytes = slurp(raw);
  fs::remove(raw);
  const std::size_t size = std::size_t(width) * height * 3;
  std::vector<std::string> frames;
  for (std::size_t at = 0; at + size <= bytes.size(); at += size) frames.push_back(bytes.substr(at, size));
  EXPECT_EQ(bytes.size() % size, 0u);
  return frames;
}

// Mean absolute difference of two RGB frames, in levels of 255.
double meanError(const std::string& decoded, const render::Image& input) {
  double sum = 0;
  for (std::size_t i = 0; i < input.data.size(); ++i) sum += std::abs(int(std::uint8_t(decoded[i])) - int(input.data[i]));
  return sum / double(input.data.size());
}

// Writes `n` clip frames at `fps` into `path` with `codec`.
void writeClip(const fs::path& path, const VideoCodec& codec, double fps, int n, int width = 96, int height = 64) {
  Mp4Writer writer(path.string(), fps, codec);
  for (int k = 0; k < n; ++k) writer.add(clipFrame(width, height, k));
  EXPECT_EQ(writer.frames(), std::size_t(n));
  EXPECT_EQ(writer.finish(), codec.name);
}

// The codec of each choice, or a skip where this FFmpeg lacks its encoder.
#define CODEC_OR_SKIP(choice, codec)                   \
  VideoCodec codec;                                    \
  try {                                                \
    codec = findVideoCodec(choice);                    \
  } catch (const std::runtime_error& e) {              \
    GTEST_SKIP() << e.what();                          \
  }

class Mp4Codec : public testing::TestWithParam<VideoCodecChoice> {};

TEST_P(Mp4Codec, StreamIsWhatLeRobotWrites) {
  CODEC_OR_SKIP(GetParam(), codec);
  test::TempDir dir;
  const fs::path path = dir.path() / "clip.mp4";
  constexpr int kFrames = 13;
  writeClip(path, codec, 30, kFrames);
  const json stream = ffprobe("-count_frames -select_streams v:0 -show_entries "
                              "stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames",
                              path)
                          .at("streams")
                          .at(0);
  EXPECT_EQ(stream.at("codec_name"), codec.name);
  EXPECT_EQ(stream.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(stream.at("width"), 96);
  EXPECT_EQ(stream.at("height"), 64);
  EXPECT_EQ(stream.at("r_frame_rate"), "30/1");
  EXPECT_EQ(stream.at("nb_read_frames"), std::to_string(kFrames));

  // g=2: frames 0, 2, 4, ... are keyframes, the others not.
  const json frames = ffprobe("-select_streams v:0 -show_entries frame=key_frame,pts_time", path).at("frames");
  ASSERT_EQ(frames.size(), std::size_t(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(frames[k].at("key_frame"), k % 2 == 0 ? 1 : 0) << "frame " << k;
    EXPECT_NEAR(std::stod(frames[k].at("pts_time").get<std::string>()), k / 30.0, 1e-6) << "frame " << k;
  }
  // The container's keyframe flags (its sync samples, which seeking uses).
  const json packets = ffprobe("-select_streams v:0 -show_entries packet=flags", path).at("packets");
  ASSERT_EQ(packets.size(), std::size_t(kFrames));
  for (int k = 0; k < kFrames; ++k)
    EXPECT_EQ(packets[k].at("flags").get<std::string>().front(), k % 2 == 0 ? 'K' : '_') << "packet " << k;
  // FFmpeg's H.264 decoder also decodes the keyframes alone (its AV1
  // decoders ignore -skip_frame).
  if (codec.name == "h264") {
    const json keys =
        ffprobe("-skip_frame nokey -count_frames -select_streams v:0 -show_entries stream=nb_read_frames", path);
    EXPECT_EQ(keys.at("streams").at(0).at("nb_read_frames"), std::to_string((kFrames + 1) / 2));
  }
}

// The decoded frames against the input: a mean error of at most 3 levels
// per channel and frame. The loss is yuv420p's limited-range quantization
// (about 1 level), its half-resolution chroma on this smooth picture, and
// crf 30's quantization (LeRobot's quality, not a lossless one). Each
// decoded frame is closer to its own input than to its neighbours' (which
// differ by 12 levels in green): no frame dropped, doubled or reordered.
TEST_P(Mp4Codec, DecodedFramesMatchTheInput) {
  CODEC_OR_SKIP(GetParam(), codec);
  test::TempDir dir;
  const fs::path path = dir.path() / "clip.mp4";
  constexpr int kFrames = 10, kWidth = 96, kHeight = 64;
  writeClip(path, codec, 10, kFrames, kWidth, kHeight);
  const auto decoded = decodeRgb(path, kWidth, kHeight);
  ASSERT_EQ(decoded.size(), std::size_t(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    const double own = meanError(decoded[k], clipFrame(kWidth, kHeight, k));
    EXPECT_LT(own, 3.0) << "frame " << k;
    for (int other : {k - 1, k + 1}) {
      if (other < 0 || other >= kFrames) continue;
      EXPECT_LT(own, meanError(decoded[k], clipFrame(kWidth, kHeight, other))) << "frame " << k << " vs " << other;
    }
  }
}

// Flat frames of saturated and grey colours come back within 3 levels per
// channel (8-bit limited-range yuv420p rounds each way by about 1; a flat
// picture costs the codec nothing): the colour matrix is the BT.601 one the
// stream is tagged with and FFmpeg decodes by (BT.709 would miss red by 20+).
TEST_P(Mp4Codec, FlatColoursComeBack) {
  CODEC_OR_SKIP(GetParam(), codec);
  const std::vector<std::array<int, 3>> colours = {{255, 0, 0},   {0, 255, 0},     {0, 0, 255},    {255, 255, 255},
                                                   {0, 0, 0},     {128, 128, 128}, {200, 120, 40}, {30, 90, 220}};
  test::TempDir dir;
  const fs::path path = dir.path() / "flat.mp4";
  {
    Mp4Writer writer(path.string(), 30, codec);
    for (const auto& c : colours) {
      render::Image im = clipFrame(64, 64, 0);
      for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>(c[i % 3]);
      writer.add(im);
    }
    writer.finish();
  }
  const auto decoded = decodeRgb(path, 64, 64);
  ASSERT_EQ(decoded.size(), colours.size());
  for (std::size_t k = 0; k < colours.size(); ++k)
    for (std::size_t i = 0; i < decoded[k].size(); i += 3 * 97)  // a spread of pixels
      for (int ch = 0; ch < 3; ++ch)
        ASSERT_LE(std::abs(int(std::uint8_t(decoded[k][i + ch])) - colours[k][ch]), 3)
            << "colour " << k << " channel " << ch << " pixel " << i / 3;
}

// The same frames, the same bytes; no libavformat version ("encoder" tag)
// or creation time in the container.
TEST_P(Mp4Codec, TwoRunsGiveTheSameBytes) {
  CODEC_OR_SKIP(GetParam(), codec);
  test::TempDir dir;
  writeClip(dir.path() / "a.mp4", codec, 30, 9, 128, 96);
  writeClip(dir.path() / "b.mp4", codec, 30, 9, 128, 96);
  const std::string a = slurp(dir.path() / "a.mp4"), b = slurp(dir.path() / "b.mp4");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "two runs of the same frames differ";
  EXPECT_EQ(a.find("Lavf"), std::string::npos) << "libavformat's version in the file";
  const json format = ffprobe("-show_entries format_tags:stream_tags", dir.path() / "a.mp4");
  const json tags = format.value("format", json::object()).value("tags", json::object());
  EXPECT_FALSE(tags.contains("encoder")) << tags.dump();
  EXPECT_FALSE(tags.contains("creation_time")) << tags.dump();
}

// Frame k at k / fps for the render job's rates that are not whole numbers
// (100 Hz / 3): the rate kept as the fraction 100/3.
TEST_P(Mp4Codec, AFractionalRateKeepsItsFraction) {
  CODEC_OR_SKIP(GetParam(), codec);
  test::TempDir dir;
  const fs::path path = dir.path() / "clip.mp4";
  writeClip(path, codec, 100.0 / 3, 5);
  const json j = ffprobe("-select_streams v:0 -show_entries stream=r_frame_rate:frame=pts_time", path);
  EXPECT_EQ(j.at("streams").at(0).at("r_frame_rate"), "100/3");
  ASSERT_EQ(j.at("frames").size(), 5u);
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(std::stod(j.at("frames")[k].at("pts_time").get<std::string>()), k * 0.03, 1e-6) << "frame " << k;
}

INSTANTIATE_TEST_SUITE_P(Codecs, Mp4Codec, testing::Values(VideoCodecChoice::kAv1, VideoCodecChoice::kH264),
                         [](const testing::TestParamInfo<VideoCodecChoice>& info) {
                           return std::string(info.param == VideoCodecChoice::kAv1 ? "Av1" : "H264");
                         });

TEST(Mp4Writer, AutoIsLeRobotsAv1ThenH264AndNeverMpeg4) {
  const auto auto_codecs = videoCodecCandidates(VideoCodecChoice::kAuto);
  ASSERT_EQ(auto_codecs.size(), 2u);
  EXPECT_EQ(auto_codecs[0].encoder, "libsvtav1");
  EXPECT_EQ(auto_codecs[1].encoder, "libx264");
  CODEC_OR_SKIP(VideoCodecChoice::kAuto, codec);
  // Debian's FFmpeg (scripts/setup.sh) has libsvtav1: the default is AV1.
  std::string out;
  const bool has_svt = test::run("ffmpeg -hide_banner -encoders 2>&1 | grep -q ' libsvtav1 '", out) == 0;
  EXPECT_EQ(codec.name, has_svt ? "av1" : "h264");
}

TEST(Mp4Writer, FileAppearsWhenFinished) {
  CODEC_OR_SKIP(VideoCodecChoice::kAuto, codec);
  test::TempDir dir;
  const fs::path path = dir.path() / "clips" / "clip.mp4";
  Mp4Writer writer(path.string(), 10, codec);
  for (int k = 0; k < 4; ++k) writer.add(clipFrame(64, 64, k));
  // While writing: only a temporary that keeps the .mp4 extension.
  ASSERT_FALSE(fs::exists(path));
  const auto partial = filesIn(path.parent_path());
  ASSERT_EQ(partial.size(), 1u);
  EXPECT_NE(partial[0].find(".part-"), std::string::npos) << partial[0];
  EXPECT_EQ(fs::path(partial[0]).extension(), ".mp4") << partial[0];
  EXPECT_EQ(writer.finish(), codec.name);
  EXPECT_EQ(filesIn(path.parent_path()), std::vector<std::string>{"clip.mp4"});
}

TEST(Mp4Writer, UnfinishedOrEmptyLeavesNothing) {
  CODEC_OR_SKIP(VideoCodecChoice::kAuto, codec);
  test::TempDir dir;
  {
    Mp4Writer killed((dir.path() / "killed.mp4").string(), 10, codec);
    for (int k = 0; k < 3; ++k) killed.add(clipFrame(64, 64, k));
  }
  Mp4Writer empty((dir.path() / "empty.mp4").string(), 10, codec);
  EXPECT_EQ(empty.finish(), "");
  EXPECT_TRUE(filesIn(dir.path()).empty());
}

// An export that fails between opening an episode's videos and its first
// frame destroys opened writers that never saw a frame: that returns (SVT-AV1
// waits forever for the packets of an empty stream if asked to end it) and
// leaves nothing behind.
TEST(Mp4Writer, OpenedWithoutFramesClosesAndLeavesNothing) {
  CODEC_OR_SKIP(VideoCodecChoice::kAuto, codec);
  test::TempDir dir;
  {
    Mp4Writer writer((dir.path() / "opened.mp4").string(), 10, codec);
    writer.open(64, 64);
  }
  EXPECT_TRUE(filesIn(dir.path()).empty());
}

TEST(Mp4Writer, OpenBeforeTheFirstFrame) {
  CODEC_OR_SKIP(VideoCodecChoice::kAuto, codec);
  test::TempDir dir;
  const fs::path path = dir.path() / "episode.mp4";
  Mp4Writer writer(path.string(), 30, codec);
  writer.open(80, 64);
  EXPECT_EQ(filesIn(dir.path()).size(), 1u) << "opened: its temporary is there";
  for (int k = 0; k < 3; ++k) writer.add(clipFrame(80, 64, k));
  EXPECT_EQ(writer.finish(), codec.name);
  const json s = ffprobe("-select_streams v:0 -show_entries stream=width,height", path).at("streams").at(0);
  EXPECT_EQ(s.at("width"), 80);
  EXPECT_EQ(s.at("height"), 64);
}


TEST(Mp4Writer, AMissingEncoderIsAClearError) {
  EXPECT_NE(test::errorOf([] { videoCodecOfEncoder("mpeg4"); }).find("'mpeg4' is not one of libsvtav1, libx264"),
            std::string::npos);
  test::TempDir dir;
  const fs::path path = dir.path() / "clip.mp4";
  Mp4Writer writer(path.string(), 30, VideoCodec{"av1", "libsvtav1_missing"});
  const std::string e = test::errorOf([&] { writer.add(clipFrame(64, 64, 0)); });
  EXPECT_NE(e.find(path.string()), std::string::npos) << e;
  EXPECT_NE(e.find("no encoder libsvtav1_missing"), std::string::npos) << e;
  EXPECT_EQ(writer.finish(), "") << "never opened: nothing to finish";
  EXPECT_TRUE(filesIn(dir.path()).empty());
}

TEST(Mp4Writer, FramesOfAnotherSizeAreRefused) {
  CODEC_OR_SKIP(VideoCodecChoice::kAuto, codec);
  test::TempDir dir;
  const fs::path path = dir.path() / "clip.mp4";
  Mp4Writer writer(path.string(), 30, codec);
  writer.add(clipFrame(96, 64, 0));
  const std::string e = test::errorOf([&] { writer.add(clipFrame(64, 96, 1)); });
  EXPECT_NE(e.find(path.string() + ": a frame of 64x96 px in a video of 96x64"), std::string::npos) << e;
  Mp4Writer odd((dir.path() / "odd.mp4").string(), 30, codec);
  EXPECT_NE(test::errorOf([&] { odd.open(97, 64); }).find("even"), std::string::npos);
  if (codec.encoder == "libsvtav1") {
    Mp4Writer small((dir.path() / "small.mp4").string(), 30, codec);
    const std::string s = test::errorOf([&] { small.open(64, 48); });
    EXPECT_NE(s.find("libsvtav1 needs frames of at least 64x64 px"), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace egotwin::replay
