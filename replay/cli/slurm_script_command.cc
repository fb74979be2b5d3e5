#include "replay/cli/slurm_script_command.h"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "replay/dataset/export_manifest.h"

namespace egotwin::cli {

namespace fs = std::filesystem;

namespace {

struct SlurmArgs {
  std::string manifest, out, partition, time, account;
  std::size_t shards = 0;
  int cpus_per_task = 2, gpus_per_task = 0;
  bool keep_shards = false;
  std::vector<std::string> export_options;  // after `--`, passed to every `egotwin export`
};

// One word of a POSIX shell command.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string thisExecutable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("egotwin") : self.string();
}

std::string script(const SlurmArgs& a) {
  for (const auto& o : a.export_options)
    for (const char* own : {"--out", "--shard", "--manifest"})
      if (o == own || o.rfind(std::string(own) + "=", 0) == 0)
        throw CLI::ValidationError(std::string("slurm-script: ") + own +
                                   " is the script's to set; give the other export options after --");
  replay::readManifest(a.manifest);  // its errors now, not on the cluster
  const std::string cwd = fs::current_path().string();
  const std::string exe = thisExecutable();
  const fs::path dataset = fs::absolute(a.out);
  const std::string shards_dir = dataset.string() + ".shards";
  const std::string n = std::to_string(a.shards);
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "-of-%05zu", a.shards);

  std::string passthrough;
  for (const auto& o : a.export_options) passthrough += " " + quoted(o);
  std::string common;  // sbatch options of both jobs
  if (!a.partition.empty()) common += "#SBATCH --partition=" + a.partition + "\n";
  if (!a.account.empty()) common += "#SBATCH --account=" + a.account + "\n";
  std::string merge_flags = "--job-name=egotwin-merge --chdir=" + quoted(cwd) + " --output=egotwin-merge-%j.out";
  if (!a.partition.empty()) merge_flags += " --partition=" + quoted(a.partition);
  if (!a.account.empty()) merge_flags += " --account=" + quoted(a.account);
  std::string merge = quoted(exe) + " merge --out " + quoted(dataset.string()) + " " + quoted(shards_dir) +
                      "/shard-*" + suffix;
  if (!a.keep_shards) merge += " && rm -rf " + quoted(shards_dir);

  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# egotwin export of " << a.manifest << " into " << dataset.string() << ":\n"
    << "# a job array of " << n << " shards, then one merge job that runs once every shard\n"
    << "# has succeeded (docs/scale-out.md). Submit with: sbatch THIS_FILE\n"
    << "#SBATCH --job-name=egotwin-export\n"
    << "#SBATCH --array=0-" << a.shards - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << a.cpus_per_task << "\n";
  if (a.gpus_per_task > 0) s << "#SBATCH --gpus-per-task=" << a.gpus_per_task << "\n";
  if (!a.time.empty()) s << "#SBATCH --time=" << a.time << "\n";
  s << common << "#SBATCH --requeue\n"
    << "#SBATCH --chdir=" << cwd << "\n"
    << "#SBATCH --output=egotwin-export-%A_%a.out\n"
    << "set -euo pipefail\n"
    << "shards=" << quoted(shards_dir) << "\n"
    << "mkdir -p \"$shards\"\n"
    << "# The merge, submitted by whichever task starts first: it waits for the whole\n"
    << "# array (afterok) and is cancelled if a shard fails for good.\n"
    << "if mkdir \"$shards/.merge-submitted-$SLURM_ARRAY_JOB_ID\" 2>/dev/null; then\n"
    << "  sbatch " << merge_flags << " --dependency=afterok:\"$SLURM_ARRAY_JOB_ID\" --kill-on-invalid-dep=yes \\\n"
    << "    --wrap=" << quoted(merge) << "\n"
    << "fi\n"
    << "i=$SLURM_ARRAY_TASK_ID\n"
    << "# A requeued task resumes its shard: whole episodes are kept.\n"
    << "exec " << quoted(exe) << " export --manifest " << quoted(a.manifest) << " --shard \"$i/" << n
    << "\" --out \"$shards/$(printf 'shard-%05d-of-%05d' \"$i\" " << n << ")\"" << passthrough << "\n";
  return s.str();
}

}  // namespace

void addSlurmScriptCommand(CLI::App& app, std::function<int()>& command) {
  auto args = std::make_shared<SlurmArgs>();
  auto* cmd = app.add_subcommand(
      "slurm-script", "print a Slurm job-array script: one `egotwin export --shard` per array task, then "
                      "`egotwin merge` once all succeed (docs/scale-out.md); export options go after --");
  cmd->add_option("manifest", args->manifest, "the logs, one per line (as `egotwin export --manifest` takes them); "
                  "relative paths are read from the current folder, where the jobs run")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "the merged dataset folder; the shards are written beside it in <out>.shards")
      ->required();
  cmd->add_option("--shards", args->shards, "array tasks, one shard each")->required()->check(CLI::Range(1, 100000));
  cmd->add_option("--cpus-per-task", args->cpus_per_task, "CPUs per shard")->capture_default_str()->check(
      CLI::PositiveNumber);
  cmd->add_option("--gpus-per-task", args->gpus_per_task, "GPUs per shard (EGL renders on one)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--partition", args->partition, "Slurm partition of both jobs");
  cmd->add_option("--account", args->account, "Slurm account of both jobs");
  cmd->add_option("--time", args->time, "time limit per shard, in Slurm's format (e.g. 2:00:00)");
  cmd->add_flag("--keep-shards", args->keep_shards, "keep <out>.shards after the merge");
  cmd->add_option("export_options", args->export_options, "after --: options for every `egotwin export`");
  cmd->callback([args, &command] {
    command = [args] {
      std::cout << script(*args);
      return 0;
    };
  });
}

}  // namespace egotwin::cli
