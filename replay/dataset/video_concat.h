// MP4 files joined end to end without re-encoding, as LeRobot v3.0 puts
// many episodes into one video file per camera: its
// `concatenate_video_files` (lerobot v0.6.1,
// src/lerobot/datasets/video_utils.py) feeds an ffconcat list to FFmpeg's
// concat demuxer and copies the packets into a new MP4; so does this, with
// libavformat. The concat demuxer shifts each file's timestamps by the
// durations of the files before it, so episode i starts at the sum of the
// earlier episodes' durations: its `from_timestamp`.
//
// Ports: in  MP4 segments of one stream each, encoded alike (codec, size,
//            pixel format, time base);
//        out one MP4, written under a temporary name (twin/atomic_file.h)
//            and renamed when whole, bit-exact (no muxer version or
//            creation time), the index at the front (movflags faststart).
// Called by the LeRobot v3.0 writer and `egotwin merge`.
#pragma once

#include <string>
#include <vector>

namespace egotwin::replay {

// Frames and duration of an MP4's video stream, read from its container.
struct Mp4Info {
  long long frames = 0;
  double seconds = 0;  // the stream's duration
  int width = 0, height = 0;
  std::string codec;  // FFmpeg's codec name: "av1", "h264"
};

// Throws std::runtime_error naming the file when it is not a readable MP4
// with a video stream.
Mp4Info probeMp4(const std::string& path);

// Joins `segments` (at least one) into `out`. Throws std::runtime_error
// naming the segment that differs from the first in codec, size or pixel
// format, or a file that cannot be read or written; `out` is then left as
// it was.
void concatenateMp4(const std::vector<std::string>& segments, const std::string& out);

}  // namespace egotwin::replay
