// Private to twin/: reading a YAML file and naming a place in it, the same
// way for every YAML format the twin reads (robot configs, hand poses).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace egotwin::twin {

// The parsed file; throws ModelError naming the file when it cannot be
// opened ("cannot open <what>") or parsed (with the line).
YAML::Node loadYamlFile(const std::string& path, const std::string& what);

// "line N: field 'F'" for a node; "field 'F'" alone for one the file leaves out.
std::string yamlWhere(const YAML::Node& node, const std::string& field);

}  // namespace egotwin::twin
