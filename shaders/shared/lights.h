// Lights on the GPU: one record type for emissive triangles and KHR_lights_punctual point,
// spot and directional lights and the environment (an equirectangular map, shared/environment.h;
// a constant one is a 1x1 map), with the code that places a sample on a light and evaluates what
// it delivers to a surface point. Densities (docs/restir.md, the estimator's invariants): area
// measure on triangles, solid angle on the environment (its "area" is the unit sphere of
// directions); punctual lights are deltas (the sample is the light).
#ifndef RESTIR_LIGHTS_H
#define RESTIR_LIGHTS_H
#include "environment.h"
#include "sampling.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kLightTriangle = 0u;
RT_CONST uint kLightPoint = 1u;
RT_CONST uint kLightSpot = 2u;
RT_CONST uint kLightDirectional = 3u;
RT_CONST uint kLightEnvironment = 4u;  // the environment map (--environment): radiance from every direction

RT_CONST uint kInvalidLight = 0xFFFFFFFFu;

// Distance used for a directional light's "position" (shadow rays end there).
RT_CONST float kDirectionalDistance = 1e6f;

// 112 bytes (scalar layout).
struct LightRecord {
  vec3 p0;            // triangle: vertex 0 (world); point, spot: position (world)
  uint type;          // kLight*
  vec3 p1;            // triangle: vertex 1; spot, directional: unit direction the light travels
  float cosOuter;     // spot: cos(outerConeAngle)
  vec3 p2;            // triangle: vertex 2; environment: (cos, 0, sin) of the map's rotation about +Y
  float cosInner;     // spot: cos(innerConeAngle)
  vec3 emission;      // triangle: radiance Le (emissiveFactor x strength); point, spot: intensity
                      // x colour (cd); directional: illuminance x colour (lx); environment: the
                      // map's average radiance x intensity (its power; the map gives the radiance)
  float area;         // triangle: area (m^2)
  vec2 uv0;           // triangle: texture coordinates of the vertices (emissive texture)
  vec2 uv1;
  vec2 uv2;
  int emissiveTexture;  // triangle: bindless texture index, or kNoTexture (-1)
  uint doubleSided;     // triangle: 1 = emits from both faces
  float range;          // point, spot: glTF range (0 = infinite)
  uint pad0;
  uint pad1;
  uint pad2;
};

// A point on a light, chosen by two numbers `uv` (stored in reservoirs): for triangles two
// uniform random numbers, for the environment the map coordinates of the direction (drawn by the
// map's alias table, glsl/light_source.glsl sampleLightUv).
struct LightPoint {
  vec3 position;  // world space (directional, environment: kDirectionalDistance along the
                  // direction towards the light, relative to the receiver)
  vec3 normal;    // triangle: unit geometric normal (front face, counter-clockwise); else 0
  vec2 texcoord;  // triangle: uv for the emissive texture
};

RT_FN LightPoint lightPointFromRandom(LightRecord l, vec2 u) {
  LightPoint p;
  p.normal = vec3(0.0f);
  p.texcoord = vec2(0.0f);
  if (l.type == kLightTriangle) {
    vec3 b = sampleTriangleBarycentrics(u);
    p.position = l.p0 * b.x + l.p1 * b.y + l.p2 * b.z;
    p.normal = normalize(cross(l.p1 - l.p0, l.p2 - l.p0));
    p.texcoord = l.uv0 * b.x + l.uv1 * b.y + l.uv2 * b.z;
  } else if (l.type == kLightDirectional) {
    p.position = -l.p1 * kDirectionalDistance;  // offset by the receiver in lightIncident
  } else if (l.type == kLightEnvironment) {
    // Map coordinates u, turned by the map's rotation (environmentWorldFromMap); likewise offset.
    vec3 d = environmentMapDirectionFromUv(u);
    p.position = vec3(l.p2.x * d.x + l.p2.z * d.z, d.y, -l.p2.z * d.x + l.p2.x * d.z) * kDirectionalDistance;
  } else {
    p.position = l.p0;
  }
  return p;
}

// KHR_lights_punctual spot cone: smooth falloff between the cone angles, squared.
RT_FN float spotAttenuation(LightRecord l, vec3 lightToSurface) {
  float scale = 1.0f / max(0.001f, l.cosInner - l.cosOuter);
  float offset = -l.cosOuter * scale;
  float a = saturate(dot(l.p1, lightToSurface) * scale + offset);
  return a * a;
}

// KHR_lights_punctual range window: max(min(1 - (d / range)^4, 1), 0)^2 (0 range = off); the
// 1/d^2 falloff is applied separately.
RT_FN float rangeWindow(float range, float d) {
  if (range <= 0.0f) return 1.0f;
  float r = d / range;
  float w = saturate(1.0f - r * r * r * r);
  return w * w;
}

// What the light sample delivers to surface point x, such that the reflected radiance is
// BRDF(wo, wi) x |n . wi| x lightIncident (the integrand f = BRDF Le G V without V and the
// receiver's cosine):
//   triangle:    Le cos(theta_y) / d^2  (area measure; 0 from the back of single-sided ones)
//   point/spot:  I / d^2 (x cone x range window)
//   directional: E
//   environment: L (solid angle measure: the pdf is per steradian, lightPointPdf)
// `emission` is the light's emission at the point (the record's, times a texel if textured).
// Returns the unit direction to the light in wi and the distance in dist.
RT_FN vec3 lightIncident(LightRecord l, LightPoint p, vec3 emission, vec3 x, RT_OUT(vec3) wi, RT_OUT(float) dist) {
  if (l.type == kLightDirectional) {
    wi = -l.p1;
    dist = kDirectionalDistance;
    return emission;
  }
  if (l.type == kLightEnvironment) {
    wi = p.position * (1.0f / kDirectionalDistance);
    dist = kDirectionalDistance;
    return emission;
  }
  vec3 d = p.position - x;
  float d2 = max(dot(d, d), 1e-12f);
  dist = sqrt(d2);
  wi = d / dist;
  if (l.type == kLightTriangle) {
    float cosY = -dot(p.normal, wi);
    if (l.doubleSided != 0u) cosY = abs(cosY);
    if (cosY <= 0.0f) return vec3(0.0f);
    return emission * (cosY / d2);
  }
  float atten = rangeWindow(l.range, dist) / d2;
  if (l.type == kLightSpot) atten *= spotAttenuation(l, -wi);
  return emission * atten;
}

// Density of the sample point given the light was chosen with probability pLight:
// area measure (pLight / area) for triangles, pLight for the delta lights. For the environment
// pLight / 4 pi per steradian is the density of a constant (1x1) map only: a map's density
// depends on the direction, pLight x environmentPdfFromTexel (glsl/light_source.glsl
// lightSampleDensity, which every shader uses).
RT_FN float lightPointPdf(LightRecord l, float pLight) {
  if (l.type == kLightTriangle) return pLight / max(l.area, 1e-20f);
  if (l.type == kLightEnvironment) return pLight * (1.0f / (4.0f * kPi));
  return pLight;
}

// Whether BRDF-sampled rays can reach the light (so next-event estimation and BRDF sampling
// are combined by MIS): triangles and the environment; the punctual lights are deltas.
RT_FN bool lightIsDelta(LightRecord l) { return l.type != kLightTriangle && l.type != kLightEnvironment; }

// Emitted power (W-like units, luminance) used for power-proportional light selection.
// Directional lights and the environment have no finite power: the caller passes the scene's
// cross-section area, which receives E (directional) or pi L (environment) per unit area.
RT_FN float lightPower(LightRecord l, float directionalArea) {
  float lum = luminance(l.emission);
  if (l.type == kLightTriangle) return lum * l.area * kPi * (l.doubleSided != 0u ? 2.0f : 1.0f);
  if (l.type == kLightPoint) return lum * 4.0f * kPi;
  if (l.type == kLightSpot) return lum * kTwoPi * (1.0f - 0.5f * (l.cosInner + l.cosOuter));
  if (l.type == kLightEnvironment) return lum * kPi * directionalArea;
  return lum * directionalArea;
}

RT_END_NAMESPACE
#endif
