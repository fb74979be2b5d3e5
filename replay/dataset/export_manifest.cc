#include "replay/dataset/export_manifest.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace egotwin::replay {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string trimmed(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && isSpace(s[b])) ++b;
  while (e > b && isSpace(s[e - 1])) --e;
  return s.substr(b, e - b);
}

}  // namespace

std::vector<ManifestEntry> readManifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the manifest");
  std::vector<ManifestEntry> out;
  std::size_t line_no = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_no;
    const std::string line = trimmed(raw);
    if (line.empty() || line[0] == '#') continue;
    auto fail = [&](const std::string& why) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + why);
    };
    ManifestEntry e;
    e.line = line_no;
    std::size_t rest = 0;
    if (line[0] == '"') {
      const std::size_t close = line.find('"', 1);
      if (close == std::string::npos) fail("the quoted log path is not closed");
      e.log = line.substr(1, close - 1);
      rest = close + 1;
      if (rest < line.size() && !isSpace(line[rest])) fail("text right after the quoted path; put a space before the task");
    } else {
      while (rest < line.size() && !isSpace(line[rest])) ++rest;
      e.log = line.substr(0, rest);
    }
    if (e.log.empty()) fail("an empty log path");
    e.task = trimmed(line.substr(rest));
    out.push_back(std::move(e));
  }
  if (out.empty()) throw std::runtime_error(path + ": the manifest names no log");
  return out;
}

ExportShard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto number = [&](const std::string& s, const char* what) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9)
      throw std::invalid_argument("'" + text + "': " + what + " is not a whole number (give I/N, e.g. 0/4)");
    return static_cast<std::size_t>(std::stoul(s));
  };
  if (slash == std::string::npos) throw std::invalid_argument("'" + text + "': give I/N, e.g. 0/4");
  ExportShard s;
  s.index = number(text.substr(0, slash), "I");
  s.count = number(text.substr(slash + 1), "N");
  if (s.count == 0) throw std::invalid_argument("'" + text + "': N must be at least 1");
  if (s.index >= s.count)
    throw std::invalid_argument("'" + text + "': I must be below N (shards are numbered 0 to N-1)");
  return s;
}

std::string shardFolderName(const ExportShard& shard) {
  char s[64];
  std::snprintf(s, sizeof s, "shard-%05zu-of-%05zu", shard.index, shard.count);
  return s;
}

}  // namespace egotwin::replay
