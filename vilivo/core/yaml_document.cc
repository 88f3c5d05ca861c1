#include "vilivo/core/yaml_document.h"

#include <cmath>
#include <cstdlib>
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

std::string yamlAt(const std::string& where, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? where + ":" + std::to_string(m.line + 1) : where;
}

double yamlNumber(const YAML::Node& n, const std::string& where, const std::string& field) {
  if (!n || !n.IsScalar()) throw InputError(yamlAt(where, n), field, "a number", "a list, map or nothing");
  const std::string s = n.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0') {
    // YAML spellings of special values, which strtod does not read.
    if (s == ".nan" || s == ".NaN" || s == ".NAN") throw InputError(yamlAt(where, n), field, "a finite number", "NaN");
    if (s == ".inf" || s == "-.inf" || s == ".Inf" || s == "-.Inf")
      throw InputError(yamlAt(where, n), field, "a finite number", s);
    throw InputError(yamlAt(where, n), field, "a number", "'" + s + "'");
  }
  if (!std::isfinite(v)) throw InputError(yamlAt(where, n), field, "a finite number", s);
  return v;
}

void checkYamlKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::set<std::string>& required,
                   const std::string& where, const std::string& prefix) {
  const std::string self = prefix.empty() ? "(document)" : prefix.substr(0, prefix.size() - 1);
  if (!map || !map.IsMap()) throw InputError(yamlAt(where, map), self, "a map");
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) throw InputError(yamlAt(where, kv.first), self, "keys that are names", "a list or map as a key");
    const std::string key = kv.first.Scalar();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(yamlAt(where, kv.first), prefix + key, "one of the keys " + list, "unknown key '" + key + "'");
    }
  }
  for (const std::string& k : required)
    if (!map[k]) throw InputError(yamlAt(where, map), prefix + k, "a value", "nothing (missing)");
}

}  // namespace vilivo
