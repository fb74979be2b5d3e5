#include "twin/model_path.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "twin/errors.h"

namespace fs = std::filesystem;

namespace egotwin::twin {

namespace {

void appendList(std::vector<std::string>& dirs, const char* list) {
  if (list == nullptr) return;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) dirs.push_back(item);
}

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

}  // namespace

ModelPath ModelPath::fromEnvironment(const std::vector<std::string>& explicit_dirs) {
  std::vector<std::string> dirs = explicit_dirs;
  appendList(dirs, std::getenv("EGOTWIN_MODEL_PATH"));
  appendList(dirs, std::getenv("ROS_PACKAGE_PATH"));
  return ModelPath(std::move(dirs));
}

std::string ModelPath::findPackage(const std::string& name, const std::string& referrer) const {
  for (const auto& d : dirs_) {
    const fs::path dir(d);
    if (isDir(dir / name)) return (dir / name).string();
    if (dir.filename() == name && isDir(dir)) return dir.string();
  }
  if (!referrer.empty()) {
    for (fs::path dir = fs::absolute(referrer).parent_path();; dir = dir.parent_path()) {
      if (dir.filename() == name) return dir.string();
      if (isDir(dir / name)) return (dir / name).string();
      if (dir == dir.root_path() || dir.empty()) break;
    }
  }
  return {};
}

std::string ModelPath::resolve(const std::string& uri, const std::string& referrer,
                               const std::string& element) const {
  const std::string package_scheme = "package://";
  const std::string file_scheme = "file://";
  if (uri.rfind(package_scheme, 0) == 0) {
    const std::string rest = uri.substr(package_scheme.size());
    const auto slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    const std::string root = findPackage(name, referrer);
    if (root.empty()) {
      std::string searched;
      for (const auto& d : dirs_) searched += (searched.empty() ? "" : ", ") + d;
      throw ModelError(referrer, element,
                       "unknown package '" + name + "' in '" + uri +
                           "': no folder of that name beside the file or in the model path (" +
                           (searched.empty() ? "empty" : searched) +
                           "); add one with --model-path or EGOTWIN_MODEL_PATH");
    }
    return (fs::path(root) / inside).lexically_normal().string();
  }
  std::string path = uri.rfind(file_scheme, 0) == 0 ? uri.substr(file_scheme.size()) : uri;
  fs::path p(path);
  if (p.is_relative() && !referrer.empty()) p = fs::absolute(referrer).parent_path() / p;
  return p.lexically_normal().string();
}

}  // namespace egotwin::twin
