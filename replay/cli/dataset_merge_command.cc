#include "replay/cli/dataset_merge_command.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "replay/dataset/dataset_merge.h"

namespace egotwin::cli {

void addMergeCommand(CLI::App& app, std::function<int()>& command) {
#if EGOTWIN_HAVE_EGL  // the dataset writers come with the renderer
  struct Args {
    std::vector<std::string> datasets;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "merge", "join LeRobot v3.0 exports into one dataset: independent exports appended in the order given, or "
               "the shards of one export (`egotwin export --shard I/N`, in any order) into the dataset the single "
               "export writes");
  cmd->add_option("datasets", args->datasets, "the v3.0 dataset folders or shard folders written by `egotwin export`")
      ->required();
  cmd->add_option("--out", args->out, "the merged dataset folder (new or empty)")->required();
  cmd->callback([args, &command] {
    command = [args] {
      // A progress line on a terminal: a merge of many shards takes a while.
      const bool tty = ::isatty(2) != 0;
      int last = -1;
      const auto summary = replay::mergeDatasets(args->datasets, args->out, [&](std::size_t done, std::size_t total) {
        const int pct = total ? static_cast<int>(100 * done / total) : 100;
        if (!tty || pct == last) return;
        last = pct;
        std::fprintf(stderr, "\rmerge %3d%% (%zu/%zu)%s", pct, done, total, done == total ? "\n" : "");
      });
      if (summary.contains("shards"))
        std::cout << "merged " << summary["shards"] << " shards: " << summary["episodes"] << " episodes, "
                  << summary["frames"] << " frames, " << summary["tasks"] << " tasks into " << args->out << "\n";
      else
        std::cout << "merged " << summary["datasets"] << " datasets: " << summary["episodes"] << " episodes, "
                << summary["frames"] << " frames, " << summary["tasks"] << " tasks into " << args->out << "\n";
      return 0;
    };
  });
#else
  (void)app;
  (void)command;
#endif
}

}  // namespace egotwin::cli
