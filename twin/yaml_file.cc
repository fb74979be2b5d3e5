#include "twin/yaml_file.h"

#include "twin/errors.h"

namespace egotwin::twin {

YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ModelError(path, "", "cannot open " + what);
  } catch (const YAML::Exception& e) {
    throw ModelError(path, "line " + std::to_string(e.mark.line + 1), "malformed YAML: " + e.msg);
  }
}

std::string yamlWhere(const YAML::Node& node, const std::string& field) {
  std::string s = "field '" + field + "'";
  // A field the file leaves out has no place in it (and yaml-cpp throws
  // rather than give one).
  if (!node.IsDefined()) return s;
  const auto mark = node.Mark();
  if (mark.line >= 0) s = "line " + std::to_string(mark.line + 1) + ": " + s;
  return s;
}

}  // namespace egotwin::twin
