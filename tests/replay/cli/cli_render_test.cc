// egotwin render, run as a user runs it: the files it writes, read back by
// OpenCV and ffprobe. Skipped where EGL is unavailable.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "tests/support/egl_support.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin {
namespace {

namespace fs = std::filesystem;

std::string egotwin(const std::string& args) { return "'" + test::egotwinBinary() + "' " + args; }

TEST(CliRender, WritesFramesDepthSegmentationVideosAndCameraFiles) {
  EGOTWIN_REQUIRE_EGL();
  test::TempDir dir;
  std::string out;
  const fs::path o = dir.path() / "render";
  ASSERT_EQ(test::run(egotwin("render " + test::assetsDir() +
                              "/logs/synthetic_tomato_sorting.jsonl --duration 0.5 --every 10 --human "
                              "--video-codec h264 --out " +
                              o.string()),
                      out),
            0)
      << out;
  // About 0.5 s of log on the 100 Hz replay clock: frames 0, 10, 20, ...
  std::ifstream in(o / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  const int n = summary["frames"];
  ASSERT_GE(n, 4);
  ASSERT_LE(n, 6);
  std::vector<int> frames;
  for (int k = 0; k < n; ++k) frames.push_back(10 * k);
  EXPECT_EQ(summary["scene"], "tomato_sorting") << "the log's scenario names its scene";
  EXPECT_DOUBLE_EQ(summary["fps"].get<double>(), 10.0);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(o)) names.insert(e.path().filename().string());
  for (const auto& c : summary["cameras"]) {
    const std::string cam = c["name"];
    const int w = c["width"], h = c["height"];
    for (int f : frames) {
      char n[16];
      std::snprintf(n, sizeof n, "%06d", f);
      const cv::Mat rgb = cv::imread((o / (cam + "_" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(rgb.type(), CV_8UC3) << cam << " " << f;
      EXPECT_EQ(rgb.cols, w);
      EXPECT_EQ(rgb.rows, h);
      const cv::Mat depth = cv::imread((o / (cam + "_depth_" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(depth.type(), CV_16UC1) << cam << " " << f;
      // The table and the hands are within 2 m of every camera: some pixels 0.1-2 m.
      double lo, hi;
      cv::minMaxLoc(depth, &lo, &hi);
      EXPECT_GT(hi, 100) << cam;
      EXPECT_LT(hi, 5000) << cam;
      EXPECT_EQ(cv::imread((o / (cam + "_seg_" + n + ".png")).string(), cv::IMREAD_UNCHANGED).type(), CV_16UC1);
      EXPECT_TRUE(names.count("human_" + cam + "_" + n + ".png")) << cam << " " << f;
    }
    // The camera file reads back with OpenCV's FileStorage.
    cv::FileStorage fsr((o / (cam + ".yaml")).string(), cv::FileStorage::READ);
    ASSERT_TRUE(fsr.isOpened()) << cam;
    cv::Mat K;
    fsr["camera_matrix"] >> K;
    ASSERT_EQ(K.rows, 3) << cam;
    // ffprobe: codec (--video-codec h264), frame count, rate and size of each video.
    EXPECT_EQ(c["codec"], "h264") << cam;
    for (const std::string& video : {cam + ".mp4", "human_" + cam + ".mp4"}) {
      ASSERT_EQ(test::run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=codec_name,width,height,nb_read_frames,r_frame_rate -of csv=p=0 '" +
                              (o / video).string() + "'",
                          out),
                0)
          << out;
      std::stringstream expected;
      expected << "h264," << w << "," << h << ",10/1," << frames.size();
      EXPECT_EQ(out.substr(0, out.find('\n')), expected.str()) << video;
    }
  }
  // Nothing half-written is left.
  for (const auto& n : names) {
    EXPECT_EQ(n.find(".partial"), std::string::npos) << n;
    EXPECT_EQ(n.find(".part-"), std::string::npos) << n;  // twin::AtomicFile's temporaries
  }
}

// A log with its own video (as the EgoDex importer records one): the human
// ego view is the video's frame for the time, warped from the video's
// intrinsics to the ego camera's, not the rendered hand model.
TEST(CliRender, TheHumanViewIsTheLogsOwnVideoWhereItHasOne) {
  EGOTWIN_REQUIRE_EGL();
  test::TempDir dir;
  std::string out;
  const fs::path log = dir.path() / "demo.jsonl", video = dir.path() / "demo.mp4";
  ASSERT_EQ(test::run(egotwin("synth-log --scenario hand-exercise --duration 1 --out " + log.string()), out), 0) << out;
  // 640x480 at 30 Hz, f = 500 px, every frame one flat colour.
  auto colour = [](int k) { return cv::Vec3b(static_cast<uchar>(20 + 7 * k), static_cast<uchar>(200 - 5 * k), 90); };
  {
    cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30,
                           cv::Size(640, 480));
    ASSERT_TRUE(writer.isOpened());
    for (int k = 0; k < 30; ++k) writer.write(cv::Mat(480, 640, CV_8UC3, cv::Scalar(colour(k)[0], colour(k)[1], colour(k)[2])));
  }
  // The log's metadata names the video, its intrinsics and rate.
  std::ifstream in(log);
  std::string first, rest((std::istreambuf_iterator<char>(in.rdbuf())), {});
  std::getline(std::stringstream(rest), first);
  nlohmann::json meta = nlohmann::json::parse(first);
  meta["video"] = video.string();
  meta["camera_intrinsic"] = "[[500, 0, 320], [0, 500, 240], [0, 0, 1]]";
  meta["rate_hz"] = "30";
  in.close();
  std::ofstream(log, std::ios::trunc) << meta.dump() << rest.substr(first.size());
  const fs::path o = dir.path() / "out";
  ASSERT_EQ(test::run(egotwin("render " + log.string() +
                              " --human --cameras ego --overlay none --scene none --every 30 --no-video --out " +
                              o.string()),
                      out),
            0)
      << out;
  std::ifstream s(o / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(s)["human_video"], video.string());
  for (int f : {0, 30, 60}) {
    char n[16];
    std::snprintf(n, sizeof n, "%06d", f);
    const cv::Mat human = cv::imread((o / ("human_ego_" + std::string(n) + ".png")).string(), cv::IMREAD_COLOR);
    ASSERT_EQ(human.cols, 1280) << f;
    // Replay frame f at 100 Hz: log time f / 100 s, video frame round(0.3 f).
    const cv::Vec3b want = colour(static_cast<int>(std::lround(0.3 * f)));
    const cv::Vec3b got = human.at<cv::Vec3b>(360, 640);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(got[ch], want[ch], 8) << "frame " << f << " channel " << ch;
    // The video's left edge (u = 0) lands at 640 + (0 - 320) / 500 * 700 = 192 px; left of it, nothing.
    EXPECT_EQ(human.at<cv::Vec3b>(360, 186), cv::Vec3b(0, 0, 0)) << f;
    EXPECT_NE(human.at<cv::Vec3b>(360, 198), cv::Vec3b(0, 0, 0)) << f;
  }
}

TEST(CliRender, UnknownCamerasAndScenesAreNamed) {
  EGOTWIN_REQUIRE_EGL();
  test::TempDir dir;
  std::string out;
  const std::string log = test::assetsDir() + "/logs/synthetic_hand_exercise.jsonl";
  EXPECT_NE(test::run(egotwin("render " + log + " --duration 0.1 --cameras ego,chest --out " + dir.path().string()), out), 0);
  EXPECT_NE(out.find("no camera 'chest'"), std::string::npos) << out;
  EXPECT_NE(out.find("ego, left_wrist, right_wrist"), std::string::npos) << out;
  EXPECT_NE(test::run(egotwin("render " + log + " --duration 0.1 --scene kitchen --out " + dir.path().string()), out), 0);
  EXPECT_NE(out.find("no scene 'kitchen'"), std::string::npos) << out;
  EXPECT_NE(out.find("boxing, packaging, tomato_sorting"), std::string::npos) << out;
}

}  // namespace
}  // namespace egotwin
