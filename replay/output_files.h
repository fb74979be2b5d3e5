// Outputs are written under a temporary name and renamed when complete, so
// a failed run never leaves a file that looks finished.
#pragma once

#include <string>

namespace egotwin::replay {

void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace egotwin::replay
