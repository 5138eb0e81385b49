// The scene's lights as the GPU samples them: emissive triangles first, then punctual lights,
// then the environment (Scene::environment, when not black), as shared::LightRecord, plus an
// alias table for power-proportional selection.
#pragma once

#include <optional>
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

// The environment's record as buildLightList makes it (emission = intensity x average radiance,
// p2 = (cos, 0, sin) of the rotation), or none when it is black (no environment, a black map or
// intensity 0). GpuLights::updateEnvironment rewrites it when rotation or intensity change.
std::optional<shared::LightRecord> environmentLight(const Scene& scene);
// The area (scene units^2) that turns a directional light's illuminance, or the environment's
// radiance, into a power: the largest face of the scene's bounding box (shared::lightPower).
float lightCrossSection(const Scene& scene);

// Vose's alias method: entry i keeps item i with probability threshold_i, else gives alias_i;
// pdf_i = w_i / sum(w), aliasPdf_i = pdf of alias_i (the same float). Zero or negative weights
// are never chosen. All-zero weights give an empty table.
std::vector<shared::AliasEntry> buildAliasTable(const std::vector<float>& weights);

}  // namespace restir::scene
