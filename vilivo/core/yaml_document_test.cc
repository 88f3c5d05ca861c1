#include "vilivo/core/yaml_document.h"

#include <gtest/gtest.h>

#include "vilivo/core/error.h"

namespace vilivo {
namespace {

InputError errorOf(const std::string& text) {
  try {
    loadYamlDocument(text, "f.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << text;
  return InputError("", "", "");
}

TEST(YamlDocument, ADuplicateKeyNamesBothLines) {
  const InputError top = errorOf("a: 1\nb: 2\na: 3\n");
  EXPECT_EQ(top.file(), "f.yaml:3");
  EXPECT_EQ(top.field(), "a");
  EXPECT_NE(top.found().find("first on line 1"), std::string::npos) << top.what();
  // Nested, in a flow map and in a sequence of maps.
  EXPECT_EQ(errorOf("v:\n  w: {x: 1, x: 2}\n").field(), "v.w.x");
  const InputError seq = errorOf("cameras:\n  - name: a\n    model: kb\n  - name: b\n    name: c\n");
  EXPECT_EQ(seq.field(), "cameras[1].name");
  EXPECT_EQ(seq.file(), "f.yaml:5");
  EXPECT_NE(seq.found().find("first on line 4"), std::string::npos) << seq.what();
}

TEST(YamlDocument, SyntaxErrorsNameTheLineAndGoodDocumentsLoad) {
  EXPECT_EQ(errorOf("a: 1\nb: [1, 2\n").field(), "");
  EXPECT_NE(std::string(errorOf("a: 1\nb: [1, 2\n").what()).find("f.yaml:"), std::string::npos);
  const YAML::Node n = loadYamlDocument("a: 1\nb: {c: [1, 2], d: x}\nlist: [{k: 1}, {k: 2}]\n", "f.yaml");
  EXPECT_EQ(n["a"].as<int>(), 1);
  EXPECT_EQ(n["b"]["c"][1].as<int>(), 2);
  EXPECT_EQ(n["list"][1]["k"].as<int>(), 2);
}

}  // namespace
}  // namespace vilivo
