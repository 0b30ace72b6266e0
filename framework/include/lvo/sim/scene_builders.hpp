#pragma once
// The procedural scenes of `lvo sim`, deterministic by seed.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "lvo/sim/scene.hpp"

namespace lvo::sim {

enum class SceneKind {
  Urban,     ///< city blocks: textured facades, parked cars, trees, road markings, a raised plaza with ramp and stairs
  Corridor,  ///< an office corridor ring: few, repetitive features, lamps, sunlit windows on one side
  Field,     ///< open rolling field with a few far objects (an excavator, a container, trees, poles)
  Hallway,   ///< a 400 m straight corridor of constant cross-section: flat in geometry (only x is
             ///< unobservable), textured for the images (flush doors, posters, paint, lamps, tiles)
};
const char* to_string(SceneKind kind);
std::optional<SceneKind> scene_kind_from_string(const std::string& name);
std::string scene_kind_names();  ///< "urban, corridor, field, hallway"

/// Builds the scene with its acceleration grid, routes and light. The scene is heap-allocated
/// because trajectories keep a reference to it.
std::unique_ptr<Scene> build_scene(SceneKind kind, uint64_t seed);

std::unique_ptr<Scene> build_urban_scene(uint64_t seed);
std::unique_ptr<Scene> build_corridor_scene(uint64_t seed);
std::unique_ptr<Scene> build_field_scene(uint64_t seed);
std::unique_ptr<Scene> build_hallway_scene(uint64_t seed);

}  // namespace lvo::sim
