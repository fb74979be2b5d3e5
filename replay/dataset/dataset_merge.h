// `egotwin merge`: the episodes of several LeRobot v3.0 exports in one
// dataset (docs/datasets.md). Independent exports are appended in the order
// given and renumbered; shards of one export (the same export identity, each
// recording the global index of its first episode) keep their indices and
// are ordered by them, whatever the order given. Episode, frame and task
// indices are rewritten in the data files and the episodes table; the
// videos are copied as they are (an episode's span in its file does not
// change); the tasks are merged by text; stats.json aggregates the inputs'
// as LeRobot's aggregate_stats does. Files are not re-packed: each input
// file becomes one file of the merged dataset.
//
// Ports: in  v3.0 dataset folders written by `egotwin export`
//            (meta/egotwin_export.json and meta/egotwin_episodes.jsonl);
//        out one v3.0 dataset folder, built beside its place under a
//            temporary name and renamed when whole.
// Called by `egotwin merge`.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace egotwin::replay {

// Throws std::runtime_error naming the input and the field where inputs
// differ in fps, robot type or features, where one is not an egotwin v3.0
// export, where shards leave a gap or overlap, or when `out` exists and is
// not empty. Returns the merged dataset's totals.
nlohmann::json mergeDatasets(const std::vector<std::string>& inputs, const std::string& out);

}  // namespace egotwin::replay
