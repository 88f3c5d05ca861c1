// Procedural scenes: an outdoor parking lot, an indoor garage, and the two hard cases of the
// paper's Fig. 8 (an open area with rich ground texture and almost nothing within 7.6 m; a bare,
// uniform floor close to walls and cars). Deterministic in the seed: every random choice comes
// from CounterRng(seed, kSceneGeneration, ...), textures included, so a seed always gives the
// same file.
//
// The layouts are fixed (the scenarios in scenes/scenarios/ drive them) and only the details vary
// with the seed: textures, stains, which bays are taken, car sizes and colours, trees. World
// coordinates, metres, x east, y north, ground z = 0; docs/scenario-format.md lists the aisles.
//
//   outdoor (80 x 56 m lot): aisles A (y = 0), B (y = +19), C (y = -19), each 7 m wide, along
//     x in [-34.5, 34.5]; cross aisles at x = -34.5 and x = +34.5 (7 m wide); bays 2.5 x 5 m on
//     both sides of A, B and C for x in [-30, 30]; islands with hedges, trees and light poles
//     between back-to-back rows; curbs; facades beyond the edges.
//   indoor (56 x 41 m garage): aisles A (y = 0), B (y = +16.5), C (y = -16.5), 6.5 m wide, along
//     x in [-24.5, 24.5], cross aisles at x = +-24.5 (7 m), bays for x in [-20, 20], pillars
//     between back-to-back rows every third bay, walls, a ceiling at 2.8 m with lamps.
//   scan_poor: a 70 x 70 m plaza of paving stones; the nearest obstacles (a few kiosks and
//     trees) stand more than 8 m from the line y = 0 for x in [-25, 25].
//   feature_poor: a corridor of bare uniform epoxy floor, x in [-30, 30], between a wall at
//     y = 3.5 and a row of parked cars whose fronts reach y = -3.05.
//
// `flag_bays`: where scenarios park, these bays are kept empty (with their neighbours).
#pragma once

#include <cstdint>
#include <string>

#include "sim/scene/scene_builder.h"

namespace vilivo::sim {

enum class GeneratedSceneKind { kOutdoor, kIndoor, kScanPoor, kFeaturePoor };

// "outdoor", "indoor", "scan_poor", "feature_poor" (throws InputError naming `field` otherwise).
GeneratedSceneKind generatedSceneKindFromName(const std::string& name, const std::string& field);
const char* generatedSceneKindName(GeneratedSceneKind kind);

struct GeneratorOptions {
  int texture_size = 512;  // ground textures, pixels a side (at most 1024)
};

SceneBuilder generateScene(GeneratedSceneKind kind, uint64_t seed, const GeneratorOptions& options = {});

// The centres of the bays that the generator keeps empty (so the park scenarios have a space):
// outdoor bay north of aisle A at x = -3.75 (y in [3.5, 8.5]), indoor bay south of aisle B at
// x = 16.25 (y in [8.25, 13.25]); their neighbours are empty too.
inline constexpr double kOutdoorFreeBayX = -3.75;
inline constexpr double kIndoorFreeBayX = 16.25;

}  // namespace vilivo::sim
