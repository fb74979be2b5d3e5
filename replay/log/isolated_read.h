// Private to replay/log/: an importer run in a child process with a time
// limit, for readers whose library can hang on a crafted file and cannot
// be interrupted from inside (HDF5 1.10.8 on some variable-length string
// attributes: docs/fuzzing.md). The child reads and imports, then hands the
// log back as native JSON Lines (replay/log/log_io.h) with its warnings;
// past the limit it is killed and the import is a LogError naming the file.
// Its address space may grow by 1 GiB at most, so a file whose sizes claim
// more fails to allocate in the child instead of taking the machine's memory.
#pragma once

#include <functional>
#include <string>

#include "replay/log/importer_common.h"

namespace egotwin::replay::importers {

// `read` runs in the child with a Warnings of its own; what it throws comes
// back as a LogError (same message). `timeout_s` <= 0 runs it here instead.
TeleopLog readIsolated(const std::string& path, double timeout_s, const Warnings& warn,
                       const std::function<TeleopLog(const Warnings&)>& read);

}  // namespace egotwin::replay::importers
