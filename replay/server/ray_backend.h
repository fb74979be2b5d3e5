// The server's export jobs handed to a Ray cluster instead of its own
// workers (`egotwin serve --backend ray`, docs/scale-out.md): the job's logs
// become a manifest, and the Python launcher `python -m egotwin.ray export`
// shards them over the cluster and merges the shards into the job's folder.
// The API is the same; the job's log gets the launcher's lines, its
// progress counts whole shards, and a cancelled job stops the launcher
// (and with it its Ray tasks).
//
// Ports: in  an export command, the job's folder, the launcher's Python
//            and the cluster's address;
//        out the merged dataset in that folder, the launcher's summary.
// Called by the job runner (jobs.cc).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/commands/commands.h"

namespace egotwin::replay {

struct RayBackend {
  std::string python;   // an interpreter with the egotwin package and ray
  std::string address;  // the cluster's (ray.init(address=...)); empty: a local Ray
  int shards = 0;       // 0: the launcher's default (the cluster's CPUs)
};

// Runs the export on Ray into `out`; throws std::runtime_error with the
// launcher's last lines when it fails, CommandCancelled when hooks say so.
nlohmann::json runExportOnRay(const ExportCommand& c, const std::string& out, const CommandHooks& hooks,
                              const RayBackend& ray);

}  // namespace egotwin::replay
