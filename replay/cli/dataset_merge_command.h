// `egotwin merge DATASET... --out DATASET` on the command line
// (replay/dataset/dataset_merge.h does the work).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace egotwin::cli {

// Adds the subcommand (in a build with EGL, which the dataset writers come
// with); when it is chosen, `command` runs the merge.
void addMergeCommand(CLI::App& app, std::function<int()>& command);

}  // namespace egotwin::cli
