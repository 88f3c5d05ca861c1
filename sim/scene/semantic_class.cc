#include "sim/scene/semantic_class.h"

namespace vilivo::sim {

namespace {

struct ClassInfo {
  const char* name;
  std::array<uint8_t, 3> rgb;
};

// Colours after the Cityscapes palette where a class has a counterpart there.
constexpr ClassInfo kClasses[kNumSemanticClasses] = {
    {"invalid", {0, 0, 0}},
    {"drivable_ground", {128, 64, 128}},
    {"lane_marking", {255, 255, 255}},
    {"curb", {244, 35, 232}},
    {"wall", {102, 102, 156}},
    {"pillar", {153, 153, 153}},
    {"vehicle", {0, 0, 142}},
    {"vegetation", {107, 142, 35}},
    {"other_obstacle", {220, 220, 0}},
    {"ceiling", {70, 70, 70}},
    {"sky", {70, 130, 180}},
    {"pedestrian", {220, 20, 60}},
};

}  // namespace

const char* semanticClassName(SemanticClass c) { return kClasses[static_cast<int>(c)].name; }

std::optional<SemanticClass> semanticClassFromName(const std::string& name) {
  for (int i = 1; i < kNumSemanticClasses; ++i)
    if (name == kClasses[i].name) return static_cast<SemanticClass>(i);
  return std::nullopt;
}

std::array<uint8_t, 3> semanticClassColour(SemanticClass c) {
  return kClasses[static_cast<int>(c)].rgb;
}

}  // namespace vilivo::sim
