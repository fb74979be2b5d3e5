// Where `package://NAME/...` and relative file references in robot files lead.
//
// A package NAME is found, in order, (1) as DIR/NAME or DIR itself (when
// named NAME) for each search folder: the --model-path folders, then
// EGOTWIN_MODEL_PATH, then ROS_PACKAGE_PATH; then (2) as an ancestor folder
// of the referring file named NAME, or a folder NAME beside the file or
// beside one of its ancestors, as ROS tools find the package a URDF sits in.
#pragma once

#include <string>
#include <vector>

namespace egotwin::twin {

class ModelPath {
 public:
  ModelPath() = default;
  explicit ModelPath(std::vector<std::string> dirs) : dirs_(std::move(dirs)) {}

  // `explicit_dirs` first, then EGOTWIN_MODEL_PATH and ROS_PACKAGE_PATH
  // (colon-separated lists).
  static ModelPath fromEnvironment(const std::vector<std::string>& explicit_dirs = {});

  void append(const std::string& dir) { dirs_.push_back(dir); }
  const std::vector<std::string>& dirs() const { return dirs_; }

  // Resolves `uri` (package://NAME/rest, file:///abs, an absolute path, or a
  // path relative to the folder of `referrer`) to a file path. Throws
  // ModelError naming `referrer` and `element` for an unknown package. Does not
  // check that the file exists.
  std::string resolve(const std::string& uri, const std::string& referrer,
                      const std::string& element) const;

  // The root folder of package `name`, or "" when no search folder has it.
  std::string findPackage(const std::string& name, const std::string& referrer) const;

 private:
  std::vector<std::string> dirs_;
};

}  // namespace egotwin::twin
