#include "lvo/sim/scene_builders.hpp"

namespace lvo::sim {

const char* to_string(SceneKind kind) {
  switch (kind) {
    case SceneKind::Urban: return "urban";
    case SceneKind::Corridor: return "corridor";
    case SceneKind::Field: return "field";
    case SceneKind::Hallway: return "hallway";
  }
  return "?";
}

std::optional<SceneKind> scene_kind_from_string(const std::string& name) {
  for (const auto k : {SceneKind::Urban, SceneKind::Corridor, SceneKind::Field, SceneKind::Hallway})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

std::string scene_kind_names() { return "urban, corridor, field, hallway"; }

std::unique_ptr<Scene> build_scene(SceneKind kind, uint64_t seed) {
  switch (kind) {
    case SceneKind::Urban: return build_urban_scene(seed);
    case SceneKind::Corridor: return build_corridor_scene(seed);
    case SceneKind::Field: return build_field_scene(seed);
    case SceneKind::Hallway: return build_hallway_scene(seed);
  }
  return build_urban_scene(seed);
}

}  // namespace lvo::sim
