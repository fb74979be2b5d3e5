// MP4 files of rendered frames, encoded through FFmpeg's libraries the way
// LeRobot encodes its datasets (v0.6.1, src/lerobot/configs/video.py
// VideoEncoderConfig and src/lerobot/datasets/video_utils.py
// encode_video_frames): libsvtav1 (AV1), yuv420p, a keyframe every 2nd
// frame (g=2), crf 30, preset 12, svtav1-params fast-decode=0; else libx264
// with the same g, crf and pixel format. Never MPEG-4 part 2.
//
// Frame k has pts k in a 1/fps time base. The output is bit-exact: no
// libavformat version or creation time in the container, libx264's thread
// count fixed (SVT-AV1's output does not depend on its own), so the same
// frames give the same bytes on every run.
//
// Each file is written under a temporary name beside it (twin/atomic_file.h,
// the extension kept) and renamed when finished, so a killed run leaves no
// MP4 that looks whole. One writer may stay open across many episodes.
//
// Ports: in  RGB render::Image frames, all of one size, at a frame rate;
//        out one .mp4 per Mp4Writer.
// Called by the render job (a video per camera) and the LeRobot export (a
// video per episode and camera).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "render/image.h"
#include "replay/dataset/dataset_choices.h"

namespace egotwin::replay {

struct VideoCodec {
  std::string name;     // the stream's codec as ffprobe names it: "av1" or "h264"
  std::string encoder;  // FFmpeg's encoder: "libsvtav1" or "libx264"
};

// The encoders a choice tries, best first: kAuto libsvtav1 then libx264,
// kAv1 libsvtav1, kH264 libx264.
std::vector<VideoCodec> videoCodecCandidates(VideoCodecChoice choice);

// The first candidate of `choice` this FFmpeg build has. Throws
// std::runtime_error naming the encoders tried when it has none.
VideoCodec findVideoCodec(VideoCodecChoice choice = VideoCodecChoice::kAuto);

// The codec of FFmpeg encoder `encoder` ("libsvtav1" or "libx264"). Throws
// std::runtime_error naming it when it is neither or this build lacks it.
VideoCodec videoCodecOfEncoder(const std::string& encoder);

class Mp4Writer {
 public:
  // Parent folders created. `fps` > 0; a non-integer rate (the render job's
  // rate / every) becomes the nearest fraction with a denominator up to
  // 1001000. Nothing is opened before open() or the first frame.
  Mp4Writer(std::string path, double fps, VideoCodec codec = findVideoCodec());
  ~Mp4Writer();  // unfinished: the temporary file is removed
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // Opens the file for frames of width x height px (even sizes: yuv420p
  // halves them). Throws std::runtime_error naming the path when it cannot.
  void open(int width, int height);
  // One frame (RGB); the first opens the file at its size. Throws
  // std::runtime_error naming the path for a frame of another size.
  void add(const render::Image& image);
  std::size_t frames() const { return frames_; }
  // Flushes the encoder, closes the file and renames it into place; returns
  // the codec's name, or "" (and writes nothing) when it was never opened.
  std::string finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t frames_ = 0;
};

}  // namespace egotwin::replay
