#include "vilivo/core/path_policy.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "vilivo/core/error.h"

namespace vilivo {
namespace {

namespace fs = std::filesystem;

TEST(PathPolicy, SafeNamesAreFileNamesThatCannotClimb) {
  for (const char* ok : {"front", "outdoor-park", "paper-61d47d9ca5f1-320x200", "20261221T221834Z-7f22df9",
                         "scan+feature", "a_b.c", "FV", "x"})
    EXPECT_TRUE(isSafePathComponent(ok)) << ok;
  for (const char* bad : {"", ".", "..", "../x", "../../../x", "a/b", "/abs", ".hidden", "-rf", "a b",
                          "a\\b", "tab\there", "semi;colon", "quote'", "new\nline"})
    EXPECT_FALSE(isSafePathComponent(bad)) << bad;
  EXPECT_TRUE(isSafePathComponent(std::string(128, 'a')));
  EXPECT_FALSE(isSafePathComponent(std::string(129, 'a')));
  try {
    checkPathComponent("../../../x", "rig.yaml:12", "cameras[0].name");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("rig.yaml:12"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cameras[0].name"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'../../../x'"), std::string::npos) << msg;
  }
}

TEST(PathPolicy, InsideTheFolderWithLinksResolved) {
  const fs::path root = fs::temp_directory_path() / ("vilivo_path_policy_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "scene" / "textures");
  std::ofstream(root / "secret.bin") << "x";
  std::ofstream(root / "scene" / "textures" / "a.png") << "x";
  fs::create_symlink(root / "secret.bin", root / "scene" / "link.bin");
  const std::string scene = (root / "scene").string();
  EXPECT_TRUE(isInsideFolder((root / "scene" / "textures" / "a.png").string(), scene));
  EXPECT_TRUE(isInsideFolder((root / "scene" / "textures" / ".." / "new.bin").string(), scene));
  EXPECT_TRUE(isInsideFolder(scene, scene));
  EXPECT_FALSE(isInsideFolder((root / "scene" / ".." / "secret.bin").string(), scene));
  EXPECT_FALSE(isInsideFolder((root / "scene" / "link.bin").string(), scene));  // a link out
  EXPECT_FALSE(isInsideFolder((root / "scene-other" / "x").string(), scene));  // a shared prefix
  EXPECT_FALSE(isInsideFolder("/etc/passwd", scene));
  fs::remove_all(root);
}

}  // namespace
}  // namespace vilivo
