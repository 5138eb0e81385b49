// Scene lights to LightRecords, and Vose's alias table.
#include "scene/light_list.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace restir::scene {

std::vector<shared::AliasEntry> buildAliasTable(const std::vector<float>& weights) {
  const size_t n = weights.size();
  double total = 0.0;
  for (float w : weights) total += w > 0.0f ? double(w) : 0.0;
  if (n == 0 || !(total > 0.0)) return {};
  std::vector<shared::AliasEntry> table(n);
  std::vector<double> scaled(n);
  std::vector<uint32_t> small, large;
  small.reserve(n);
  large.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double p = weights[i] > 0.0f ? double(weights[i]) / total : 0.0;
    table[i].pdf = float(p);
    table[i].alias = uint32_t(i);
    table[i].aliasPdf = 0.0f;
    scaled[i] = p * double(n);
    (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
  }
  while (!small.empty() && !large.empty()) {
    const uint32_t s = small.back();
    small.pop_back();
    const uint32_t l = large.back();
    table[s].threshold = float(scaled[s]);
    table[s].alias = l;
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Leftovers are 1 up to rounding.
  for (uint32_t i : large) table[i].threshold = 1.0f, table[i].alias = i;
  for (uint32_t i : small) table[i].threshold = table[i].pdf > 0.0f ? 1.0f : 0.0f, table[i].alias = i;
  // A zero-weight item left with threshold 0 and alias to itself would be chosen; point it at
  // the heaviest item instead.
  uint32_t heaviest = 0;
  for (uint32_t i = 1; i < n; ++i) heaviest = weights[i] > weights[heaviest] ? i : heaviest;
  for (size_t i = 0; i < n; ++i) {
    if (table[i].alias == i && table[i].threshold < 1.0f) table[i].alias = heaviest;
  }
  for (shared::AliasEntry& e : table) e.aliasPdf = table[e.alias].pdf;
  return table;
}

std::optional<shared::LightRecord> environmentLight(const Scene& scene) {
  // A map's power comes from its average radiance x intensity (a constant map's average is its
  // value, so both forms get the same power); a black map is no light.
  const EnvironmentMap* map = scene.environmentMap.get();
  const glm::vec3 environment = map ? (map->black() ? glm::vec3(0.0f) : map->averageRadiance() * map->intensity())
                                    : scene.environment;
  if (!(environment.x > 0.0f || environment.y > 0.0f || environment.z > 0.0f)) return std::nullopt;
  shared::LightRecord r{};
  r.type = shared::kLightEnvironment;
  r.emission = environment;
  const shared::EnvironmentMapInfo info = map ? map->info() : shared::EnvironmentMapInfo{};
  r.p2 = map ? glm::vec3(info.rotationCos, 0.0f, info.rotationSin) : glm::vec3(1.0f, 0.0f, 0.0f);
  r.emissiveTexture = shared::kNoTexture;
  return r;
}

float lightCrossSection(const Scene& scene) {
  // A directional light's "power": its illuminance over the scene's cross-section.
  const Bounds b = scene.bounds();
  const glm::vec3 e = b.valid() ? b.extent() : glm::vec3(1.0f);
  return std::max(1e-6f, std::max({e.x * e.y, e.y * e.z, e.x * e.z}));
}

LightList buildLightList(const Scene& scene) {
  LightList list;
  list.lights.reserve(scene.emissiveTriangles.size() + scene.punctualLights.size());
  for (const EmissiveTriangle& t : scene.emissiveTriangles) {
    shared::LightRecord r{};
    r.type = shared::kLightTriangle;
    r.p0 = t.p0;
    r.p1 = t.p1;
    r.p2 = t.p2;
    r.emission = t.emission;
    r.area = t.area();
    r.uv0 = t.uv0;
    r.uv1 = t.uv1;
    r.uv2 = t.uv2;
    r.emissiveTexture = t.emissiveTexture;
    r.doubleSided = t.doubleSided ? 1u : 0u;
    if (!(r.area > 0.0f)) continue;  // degenerate: can never be sampled
    list.lights.push_back(r);
  }
  list.triangleCount = uint32_t(list.lights.size());
  for (const PunctualLight& p : scene.punctualLights) {
    shared::LightRecord r{};
    r.emission = p.color * p.intensity;
    r.range = p.range;
    r.emissiveTexture = shared::kNoTexture;
    switch (p.type) {
      case PunctualLight::Type::Point:
        r.type = shared::kLightPoint;
        r.p0 = p.position;
        break;
      case PunctualLight::Type::Spot:
        r.type = shared::kLightSpot;
        r.p0 = p.position;
        r.p1 = glm::normalize(p.direction);
        r.cosOuter = std::cos(p.outerConeAngle);
        r.cosInner = std::cos(p.innerConeAngle);
        break;
      case PunctualLight::Type::Directional:
        r.type = shared::kLightDirectional;
        r.p1 = glm::normalize(p.direction);
        break;
    }
    list.lights.push_back(r);
  }
  if (const std::optional<shared::LightRecord> environment = environmentLight(scene)) {
    list.environmentIndex = uint32_t(list.lights.size());
    list.lights.push_back(*environment);
  }
  const float crossSection = lightCrossSection(scene);
  list.power.reserve(list.lights.size());
  for (const auto& l : list.lights) list.power.push_back(shared::lightPower(l, crossSection));
  list.powerTable = buildAliasTable(list.power);
  return list;
}

}  // namespace restir::scene
