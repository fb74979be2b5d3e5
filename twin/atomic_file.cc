#include "twin/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace egotwin::twin {

namespace {

// Unique per process and per file: several writers (threads of one server,
// or processes sharing a folder) never share a temporary name.
std::string temporaryName(const std::string& path, AtomicFile::TemporaryName naming) {
  static std::atomic<unsigned> counter{0};
  const std::string part = ".part-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  if (naming == AtomicFile::TemporaryName::kAppended) return path + part;
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + part + p.extension().string())).string();
}

}  // namespace

AtomicFile::AtomicFile(std::string path, TemporaryName naming)
    : path_(std::move(path)), temp_(temporaryName(path_, naming)) {
  const fs::path target(path_);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
}

AtomicFile::~AtomicFile() {
  if (open_) discard();
}

void AtomicFile::commit() {
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) {
    discard();
    throw std::runtime_error("cannot rename " + temp_ + " to " + path_ + ": " + ec.message());
  }
  open_ = false;
}

void AtomicFile::discard() {
  std::error_code ec;
  fs::remove(temp_, ec);
  open_ = false;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  {
    errno = 0;
    std::ofstream out(file.temporaryPath(), std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    // The stream keeps no reason; errno still holds the failing call's (a full disk: ENOSPC).
    if (!out)
      throw std::runtime_error("cannot write " + file.temporaryPath() + (errno ? ": " + std::string(std::strerror(errno)) : ""));
  }
  file.commit();
}

}  // namespace egotwin::twin
