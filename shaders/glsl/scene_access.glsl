// GLSL-only: descriptor set kSetScene (geometry, materials, textures, lights, environment map:
// shared/bindings.h), the environment's radiance and density by direction, and hit
// reconstruction from a visibility record.
// Included by every shader that reads scene data. Compute shaders define RESTIR_COMPUTE
// first: they see everything but the TLAS (tracing is for ray-tracing stages only).
#ifndef RESTIR_SCENE_ACCESS_GLSL
#define RESTIR_SCENE_ACCESS_GLSL

#ifndef RESTIR_COMPUTE
#extension GL_EXT_ray_tracing : require
#endif
#extension GL_EXT_buffer_reference2 : require
#extension GL_EXT_nonuniform_qualifier : require

#include "shared/alias_table.h"
#include "shared/bindings.h"
#include "shared/environment.h"
#include "shared/lights.h"
#include "shared/scene_types.h"
#include "passes/gbuffer/gbuffer_io.h"

#ifndef RESTIR_COMPUTE
layout(set = kSetScene, binding = kSceneBindingTlas) uniform accelerationStructureEXT uTlas;
#endif
layout(set = kSetScene, binding = kSceneBindingInstances, scalar) readonly buffer InstanceBuffer { InstanceRecord instances[]; } uInstances;
layout(set = kSetScene, binding = kSceneBindingGeometries, scalar) readonly buffer GeometryBuffer { GeometryRecord geometries[]; } uGeometries;
layout(set = kSetScene, binding = kSceneBindingMaterials, scalar) readonly buffer MaterialBuffer { Material materials[]; } uMaterials;
layout(set = kSetScene, binding = kSceneBindingLights, scalar) readonly buffer LightBuffer { LightRecord lights[]; } uLights;
layout(set = kSetScene, binding = kSceneBindingLightAlias, scalar) readonly buffer AliasBuffer { AliasEntry entries[]; } uAlias;
layout(set = kSetScene, binding = kSceneBindingEmitters, scalar) readonly buffer EmitterBuffer { uint e[]; } uEmitters;
layout(set = kSetScene, binding = kSceneBindingEnvironmentMap) uniform sampler2D uEnvironmentMap;
layout(set = kSetScene, binding = kSceneBindingEnvironmentAlias, scalar) readonly buffer EnvironmentAliasBuffer { AliasEntry entries[]; } uEnvironmentAlias;
layout(set = kSetScene, binding = kSceneBindingEnvironmentInfo, scalar) readonly buffer EnvironmentInfoBuffer { EnvironmentMapInfo info; } uEnvironment;
layout(set = kSetScene, binding = kSceneBindingTextures) uniform sampler2D uTextures[];

layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer VertexRef { Vertex v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer IndexRef { uint i[]; };

vec4 sampleTexture(int index, vec2 uv) {
  return textureLod(uTextures[nonuniformEXT(index)], uv, 0.0);
}

// ---- The environment map (docs/environment.md) -------------------------------------------------

// Radiance (intensity x the bilinearly filtered map) at map coordinates uv: the sampler's
// linear filter with u repeating and v clamped is environmentBilinearTaps' lookup.
vec3 environmentRadianceAtUv(vec2 uv) {
  return textureLod(uEnvironmentMap, uv, 0.0).xyz * uEnvironment.info.intensity;
}

// Radiance arriving from world direction `direction` (towards the sky; need not be unit length).
vec3 environmentRadiance(vec3 direction) {
  return environmentRadianceAtUv(environmentUvFromDirection(uEnvironment.info, direction));
}

// The solid-angle density (1/sr) with which the map's alias table draws map coordinates uv:
// P_i / Omega_i of the texel holding uv (0 for texels never drawn and for a black map).
float environmentDensityAtUv(vec2 uv) {
  uint texel = environmentTexelFromUv(uEnvironment.info, uv);
  return environmentPdfFromTexel(uEnvironment.info, texel, uEnvironmentAlias.entries[texel].pdf);
}

// The same density for a world direction (what a BRDF ray that escapes sees, for MIS).
float environmentDensity(vec3 direction) {
  return environmentDensityAtUv(environmentUvFromDirection(uEnvironment.info, direction));
}

struct TriangleVertices {
  Vertex v0;
  Vertex v1;
  Vertex v2;
};

TriangleVertices fetchTriangle(GeometryRecord geo, uint primitiveId) {
  IndexRef idx = IndexRef(geo.indexAddress);
  VertexRef vtx = VertexRef(geo.vertexAddress);
  uint base = 3u * primitiveId;
  TriangleVertices t;
  t.v0 = vtx.v[idx.i[base + 0u]];
  t.v1 = vtx.v[idx.i[base + 1u]];
  t.v2 = vtx.v[idx.i[base + 2u]];
  return t;
}

vec2 interpolateUv(TriangleVertices t, vec3 b) { return t.v0.uv * b.x + t.v1.uv * b.y + t.v2.uv * b.z; }

// Base colour alpha (factor x texture): what the MASK cutoff compares against.
float materialAlpha(Material m, vec2 uv) {
  float a = m.baseColorFactor.w;
  if (m.baseColorTexture >= 0) a *= sampleTexture(m.baseColorTexture, uv).w;
  return a;
}

// Everything a pass needs about a surface point.
struct SurfaceHit {
  vec3 position;       // world space
  vec3 objectPosition; // object space
  vec3 normal;         // shading normal, world space, unit, on the side the ray came from
  vec3 geoNormal;      // geometric normal, world space, unit, on the side the ray came from
  vec3 baseColor;      // linear
  float alpha;
  float roughness;     // perceptual [0,1]
  float metalness;     // [0,1]
  vec3 emission;       // emitted radiance (0 from the back of single-sided emitters)
  bool frontFacing;
  uint materialIndex;
};

SurfaceHit reconstructSurface(PrimaryPayload p, vec3 rayDirection) {
  InstanceRecord inst = uInstances.instances[p.instanceId];
  GeometryRecord geo = uGeometries.geometries[inst.firstGeometry + p.geometryIndex];
  Material mat = uMaterials.materials[geo.materialIndex];
  TriangleVertices t = fetchTriangle(geo, p.primitiveId);
  vec3 b = vec3(1.0 - p.barycentrics.x - p.barycentrics.y, p.barycentrics.x, p.barycentrics.y);

  SurfaceHit s;
  s.materialIndex = geo.materialIndex;
  s.objectPosition = t.v0.position * b.x + t.v1.position * b.y + t.v2.position * b.z;
  s.position = (inst.worldFromObject * vec4(s.objectPosition, 1.0)).xyz;
  mat3 normalFromObject = transpose(inverse(mat3(inst.worldFromObject)));
  // Object-space counter-clockwise normal through the inverse transpose: the front side in
  // world space, negative determinants included (glTF's winding rule).
  vec3 ng = normalize(normalFromObject * cross(t.v1.position - t.v0.position, t.v2.position - t.v0.position));
  vec3 n = normalize(normalFromObject * (t.v0.normal * b.x + t.v1.normal * b.y + t.v2.normal * b.z));
  vec2 uv = interpolateUv(t, b);
  s.frontFacing = dot(ng, rayDirection) < 0.0;

  if (mat.normalTexture >= 0) {
    vec4 tangentObj = t.v0.tangent * b.x + t.v1.tangent * b.y + t.v2.tangent * b.z;
    vec3 tg = (inst.worldFromObject * vec4(tangentObj.xyz, 0.0)).xyz;
    tg = tg - n * dot(n, tg);
    float tl = length(tg);
    if (tl > 1e-8) {
      tg /= tl;
      float sign = (tangentObj.w < 0.0 ? -1.0 : 1.0) * inst.determinantSign;
      vec3 bt = sign * cross(n, tg);
      vec3 tn = sampleTexture(mat.normalTexture, uv).xyz * 2.0 - 1.0;
      tn.xy *= mat.normalScale;
      vec3 mapped = tg * tn.x + bt * tn.y + n * tn.z;
      float ml = length(mapped);
      if (ml > 1e-8) n = mapped / ml;
    }
  }
  // Shade the side the ray came from (double-sided back faces; single-sided back faces are
  // culled on primary rays).
  if (!s.frontFacing) {
    ng = -ng;
    n = -n;
  }
  s.geoNormal = ng;
  s.normal = n;

  vec4 base = mat.baseColorFactor;
  if (mat.baseColorTexture >= 0) base *= sampleTexture(mat.baseColorTexture, uv);
  s.baseColor = base.xyz;
  s.alpha = base.w;
  s.roughness = mat.roughnessFactor;
  s.metalness = mat.metallicFactor;
  if (mat.metallicRoughnessTexture >= 0) {
    vec4 mr = sampleTexture(mat.metallicRoughnessTexture, uv);
    s.roughness *= mr.y;
    s.metalness *= mr.z;
  }
  vec3 e = mat.emissiveFactor * mat.emissiveStrength;
  if (mat.emissiveTexture >= 0) e *= sampleTexture(mat.emissiveTexture, uv).xyz;
  s.emission = (s.frontFacing || mat.doubleSided != 0u) ? e : vec3(0.0);
  return s;
}

#endif
