// Which logs an export takes, and which of them one shard of it writes
// (docs/scale-out.md).
//
// A manifest is a text file, one log per line: its path (relative to the
// current folder, or absolute; in double quotes when it holds spaces),
// optionally followed by whitespace and the task of its episodes, which
// then stands in for the log's own. Blank lines and lines starting with
// '#' are skipped.
//
// Shard I of N writes the contiguous run of logs [floor(I L / N),
// floor((I + 1) L / N)) of the export's L logs, and so the global episodes
// of those logs: shards never share an episode, and together they write
// every one.
//
// Ports: in  a manifest file, a shard's "I/N";
//        out the logs with their tasks, a shard's range of logs.
// Called by `egotwin export` and `egotwin slurm-script`.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace egotwin::replay {

struct ManifestEntry {
  std::string log;   // as written in the manifest
  std::string task;  // empty: the log's own task
  std::size_t line = 0;
};

// Throws std::runtime_error naming the file and line of what it cannot read
// (an unclosed quote, an empty path) and when the file holds no log.
std::vector<ManifestEntry> readManifest(const std::string& path);

struct ExportShard {
  std::size_t index = 0, count = 1;  // shard `index` of `count`
  // The logs this shard writes: [first, last) of `logs`.
  std::size_t firstLog(std::size_t logs) const { return index * logs / count; }
  std::size_t endLog(std::size_t logs) const { return (index + 1) * logs / count; }
};

// "I/N" with 0 <= I < N; throws std::invalid_argument saying what is wrong.
ExportShard parseShard(const std::string& text);

// The shard folder name a launcher gives shard I of N: "shard-00002-of-00004".
std::string shardFolderName(const ExportShard& shard);

}  // namespace egotwin::replay
