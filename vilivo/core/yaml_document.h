// A user's YAML file (rig, scenario, calibration) parsed once, the same way everywhere: a syntax
// error names the file and line, and a key given twice in one map is an error naming both lines
// (yaml-cpp would silently keep the first).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace vilivo {

// Throws InputError("where:line", ...) for invalid YAML or a duplicate key anywhere in the document.
YAML::Node loadYamlDocument(const std::string& text, const std::string& where);

}  // namespace vilivo
