// `egotwin serve`: batch jobs over HTTP and the live teleop stream over a
// WebSocket (replay/server/server.h does the work; docs/server.md), export
// jobs optionally on a Ray cluster (docs/scale-out.md).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace egotwin::cli {

// Adds the subcommand; when it is chosen, `command` serves until SIGTERM or SIGINT.
void addServeCommand(CLI::App& app, std::function<int()>& command);

}  // namespace egotwin::cli
