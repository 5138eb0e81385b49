// The scene's lights as the GPU samples them: emissive triangles first, then punctual lights,
// then the environment (Scene::environment, when not black), as shared::LightRecord, plus an
// alias table for power-proportional selection.
#pragma once

#include <vector>

#include "scene/scene.h"
#include "shared/alias_table.h"
#include "shared/lights.h"

namespace restir::scene {

struct LightList {
  std::vector<shared::LightRecord> lights;   // emissive triangles, then punctual lights
  std::vector<float> power;                  // per light, shared::lightPower (luminance units)
  std::vector<shared::AliasEntry> powerTable;  // alias table over `power`
  uint32_t triangleCount = 0;                // lights[0, triangleCount) are triangles
  uint32_t environmentIndex = shared::kInvalidLight;  // the environment's record (the last), if any
};

LightList buildLightList(const Scene& scene);

// Vose's alias method: entry i keeps item i with probability threshold_i, else gives alias_i;
// pdf_i = w_i / sum(w). Zero or negative weights are never chosen. All-zero weights give an
// empty table.
std::vector<shared::AliasEntry> buildAliasTable(const std::vector<float>& weights);

}  // namespace restir::scene
