// One way for `replay`, `audit` and `import` to open a recording: a native
// log (.jsonl, .csv) or a file an importer reads, named by --from or told
// apart by its extension and first line.
#pragma once

#include <optional>
#include <string>

#include "replay/log/importers.h"
#include "replay/log/log_io.h"

namespace egotwin::replay {

// The format a file is in: `from` when given ("native", "manus-csv",
// "egodex", "keypoints-csv", ...), else a folder (with metadata.yaml, or
// .mcap or .db3 files) or a .mcap or .db3 file is a ROS 2 bag, .h5/.hdf5 is EgoDex, .jsonl native, and
// a .csv by its first line (MANUS Core's `Frame,Elapsed_Time_In_Milliseconds`,
// a keypoints header `frame|t,j0_x` with or without left_/right_, else native).
// Returns nullopt for native.
std::optional<ImportFormat> logFormatOf(const std::string& path, const std::string& from = "");

TeleopLog openLog(const std::string& path, const std::string& from, const ImportOptions& options,
                  LogReadReport* report = nullptr);

}  // namespace egotwin::replay
