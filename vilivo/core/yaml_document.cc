#include "vilivo/core/yaml_document.h"

#include <map>

#include "vilivo/core/error.h"

namespace vilivo {

namespace {

void rejectDuplicateKeys(const YAML::Node& node, const std::string& where, const std::string& path) {
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("<complex key>");
      const int line = it->first.Mark().line + 1;
      const auto [seen, inserted] = first_line.emplace(key, line);
      if (!inserted)
        throw InputError(where + ":" + std::to_string(line), path.empty() ? key : path + "." + key,
                         "each key once in a map", "'" + key + "' again (first on line " +
                                                       std::to_string(seen->second) + ")");
      rejectDuplicateKeys(it->second, where, path.empty() ? key : path + "." + key);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i)
      rejectDuplicateKeys(node[i], where, path + "[" + std::to_string(i) + "]");
  }
}

}  // namespace

YAML::Node loadYamlDocument(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ":" + std::to_string(e.mark.line + 1), "", "valid YAML", e.msg);
  }
  rejectDuplicateKeys(root, where, "");
  return root;
}

}  // namespace vilivo
