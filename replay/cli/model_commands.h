// `egotwin inspect` and `egotwin fk`: what a robot model is, and where its
// links are at a configuration.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace egotwin::cli {

// Each adds its subcommand; when it is chosen, `command` runs it.
void addInspectCommand(CLI::App& app, std::function<int()>& command);
void addFkCommand(CLI::App& app, std::function<int()>& command);

}  // namespace egotwin::cli
