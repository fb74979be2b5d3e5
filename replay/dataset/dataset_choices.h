// The dataset export's choices, without the export (which needs EGL): the
// command options name them (replay/commands/options.h).
#pragma once

namespace egotwin::replay {

// kLeRobot: v3.0, today's LeRobot; kLeRobotV21: v2.1, what openpi's pinned
// LeRobot reads; kAloha: ALOHA-style HDF5.
enum class DatasetFormat { kLeRobot, kLeRobotV21, kAloha };

// Which episodes each log gives: the robot twin, the human view, or both
// (robot first, then human, adjacent episode indices).
enum class EmbodimentChoice { kRobot, kHuman, kBoth };

// Which video encoder the export and the render job use
// (replay/dataset/video_writer.h): kAuto libsvtav1 (LeRobot's default) where
// FFmpeg has it, else libx264; kAv1 and kH264 only that one.
enum class VideoCodecChoice { kAuto, kAv1, kH264 };

}  // namespace egotwin::replay
