// `egotwin slurm-script MANIFEST --out DATASET --shards N [-- EXPORT OPTIONS]`:
// prints a Slurm job-array script that exports one shard per array task and
// submits, once, the merge that waits for the whole array (docs/scale-out.md).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace egotwin::cli {

// Adds the subcommand; when it is chosen, `command` prints the script.
void addSlurmScriptCommand(CLI::App& app, std::function<int()>& command);

}  // namespace egotwin::cli
