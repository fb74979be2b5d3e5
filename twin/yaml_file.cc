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
  const auto mark = node.Mark();
  std::string s = "field '" + field + "'";
  if (mark.line >= 0) s = "line " + std::to_string(mark.line + 1) + ": " + s;
  return s;
}

}  // namespace egotwin::twin
