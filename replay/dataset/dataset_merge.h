// `egotwin merge`: the episodes of several LeRobot v3.0 exports in one
// dataset (docs/datasets.md). Independent exports are appended in the order
// given and renumbered: episode, frame and task indices are rewritten in
// the data files and the episodes table; the videos are copied as they are
// (an episode's span in its file does not change); the tasks are merged by
// text; stats.json aggregates the inputs' as LeRobot's aggregate_stats
// does; each input file becomes one file of the merged dataset.
//
// Shards of one export (`egotwin export --shard I/N`: every one of the N,
// in any order) are joined into the dataset the single export would have
// written, byte for byte in data and meta/ and frame for frame in videos:
// each staged episode is staged again under its global indices (rows and
// their statistics), and the v3.0 writer lays them out and joins them as
// it does an export's (lerobot_v30_writer.h). Nothing of the shards (their
// number, names or order) reaches meta/.
//
// Ports: in  v3.0 dataset folders written by `egotwin export`
//            (meta/egotwin_export.json and meta/egotwin_episodes.jsonl),
//            or shard folders (meta/egotwin_shard.json, .staging/);
//        out one v3.0 dataset folder, built beside its place under a
//            temporary name and renamed when whole.
// Called by `egotwin merge`.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace egotwin::replay {

// Throws std::runtime_error naming the input and the field where inputs
// differ in fps, robot type or features, where one is not an egotwin v3.0
// export, where a shard is missing, given twice or of another export, or
// when `out` exists and is not empty; nothing is left at `out` then.
// Returns the merged dataset's totals.
// `progress(done, total)` after each episode staged again (shards) or each
// input copied (independent exports).
nlohmann::json mergeDatasets(const std::vector<std::string>& inputs, const std::string& out,
                             const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace egotwin::replay
