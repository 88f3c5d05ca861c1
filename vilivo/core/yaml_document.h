// A user's YAML file (rig, scenario, calibration) parsed once, the same way everywhere: a syntax
// error names the file and line, and a key given twice in one map is an error naming both lines
// (yaml-cpp would silently keep the first).
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

namespace vilivo {

// Throws InputError("where:line", ...) for invalid YAML or a duplicate key anywhere in the document.
YAML::Node loadYamlDocument(const std::string& text, const std::string& where);

// The fields of such a document, named in errors the same way by every parser.
// Where a node sits: "file:line" (the file alone when the node has no mark).
std::string yamlAt(const std::string& where, const YAML::Node& node);
// A finite number (YAML's .nan and .inf refused by name); InputError naming the line and field.
double yamlNumber(const YAML::Node& node, const std::string& where, const std::string& field);
// `map` a map whose keys are names in `allowed`, with every key of `required`; InputError naming
// prefix + key (prefix ends with '.' or is empty) otherwise.
void checkYamlKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::set<std::string>& required,
                   const std::string& where, const std::string& prefix);

}  // namespace vilivo
