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

}  // namespace egotwin::replay
