// The dataset export's choices, without the export (which needs EGL): the
// command options name them (replay/commands/options.h).
#pragma once

namespace egotwin::replay {

enum class DatasetFormat { kLeRobot, kAloha };

// Which episodes each log gives: the robot twin, the human view, or both
// (robot first, then human, adjacent episode indices).
enum class EmbodimentChoice { kRobot, kHuman, kBoth };

// Which video encoder the export and the render job use
// (replay/dataset/video_writer.h): kAuto libsvtav1 (LeRobot's default) where
// FFmpeg has it, else libx264; kAv1 and kH264 only that one.
enum class VideoCodecChoice { kAuto, kAv1, kH264 };

}  // namespace egotwin::replay
