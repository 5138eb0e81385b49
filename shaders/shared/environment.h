// Equirectangular (latitude-longitude) environment maps: the direction <-> map convention, the
// bilinear lookup taps, and importance sampling by one alias table over the texels. Built by
// scene/environment_map.cpp and read by the lighting shaders; docs/environment.md explains it.
//
// Convention. +Y is up. Map coordinates uv are in [0,1]^2, u to the right, v down, texel (x, y)
// covering [x, x+1) / width x [y, y+1) / height, row y = 0 at the top of the image:
//   polar angle from +Y  theta = pi v        (row 0 is the zenith, the last row the nadir)
//   azimuth about +Y     phi = 2 pi (u - 1/2)
//   map direction        (sin(phi) sin(theta), cos(theta), -cos(phi) sin(theta))
// so the centre column (u = 1/2) looks down -Z (glTF's forward axis), u = 3/4 looks along +X and
// u = 0 and 1 along +Z: seen from inside, the image is not mirrored. A world direction is the
// map direction turned about +Y by the rotation angle (right-handed: at +90 degrees the centre
// column looks along -X).
//
// Sampling. Texel i is drawn with probability P_i proportional to its weight (the luminance of
// the bilinearly filtered map averaged over the texel, times the texel's solid angle; built on
// the CPU), and the direction is then uniform in solid angle within the texel, so the density is
// constant over a texel: pdf = P_i / Omega_i per steradian. The same function of direction is
// the pdf a BRDF ray that escapes sees (environmentPdfFromTexel).
#ifndef RESTIR_ENVIRONMENT_H
#define RESTIR_ENVIRONMENT_H
#include "alias_table.h"
#include "math_constants.h"

RT_BEGIN_NAMESPACE

#ifdef __cplusplus
using std::asin;
RT_FN float environmentAtan2(float y, float x) { return std::atan2(y, x); }
#else
float environmentAtan2(float y, float x) { return atan(y, x); }
#endif

// 32 bytes (scalar layout). What a shader needs besides the texel array (RGB radiance, row-major,
// texel (x, y) at index y * width + x) and the alias table (one AliasEntry per texel, same index).
struct EnvironmentMapInfo {
  vec3 averageRadiance;  // (1 / 4 pi) x the integral of the stored radiance over the sphere
                         // (W m^-2 sr^-1, before `intensity`): light selection's power comes from it
  float intensity;       // scale applied to the stored radiance (--environment-intensity)
  uint width;            // texels; the alias table has width x height entries
  uint height;
  float rotationCos;     // cos and sin of the rotation about +Y (--environment-rotation)
  float rotationSin;
};

// Map direction -> world direction: turned about +Y by the rotation angle.
RT_FN vec3 environmentWorldFromMap(EnvironmentMapInfo e, vec3 d) {
  return vec3(e.rotationCos * d.x + e.rotationSin * d.z, d.y, -e.rotationSin * d.x + e.rotationCos * d.z);
}

// World direction -> map direction (the inverse turn).
RT_FN vec3 environmentMapFromWorld(EnvironmentMapInfo e, vec3 d) {
  return vec3(e.rotationCos * d.x - e.rotationSin * d.z, d.y, e.rotationSin * d.x + e.rotationCos * d.z);
}

// The unit map direction of map coordinates uv (the convention above).
RT_FN vec3 environmentMapDirectionFromUv(vec2 uv) {
  float theta = kPi * uv.y;
  float phi = kTwoPi * (uv.x - 0.5f);
  float sinTheta = sin(theta);
  return vec3(sin(phi) * sinTheta, cos(theta), -cos(phi) * sinTheta);
}

// Map coordinates of a map direction (need not be unit length): u in [0,1], v in [0,1]. The
// poles, where the azimuth is undefined, get u = 1/2.
RT_FN vec2 environmentUvFromMapDirection(vec3 d) {
  float horizontal = sqrt(d.x * d.x + d.z * d.z);
  float theta = environmentAtan2(horizontal, d.y);
  float u = horizontal > 0.0f ? environmentAtan2(d.x, -d.z) * (1.0f / kTwoPi) + 0.5f : 0.5f;
  return vec2(u, theta * kInvPi);
}

RT_FN vec3 environmentDirectionFromUv(EnvironmentMapInfo e, vec2 uv) {
  return environmentWorldFromMap(e, environmentMapDirectionFromUv(uv));
}

RT_FN vec2 environmentUvFromDirection(EnvironmentMapInfo e, vec3 direction) {
  return environmentUvFromMapDirection(environmentMapFromWorld(e, direction));
}

// The texel holding map coordinates uv (index y * width + x; u = 1 or v = 1 fall in the last).
RT_FN uint environmentTexelFromUv(EnvironmentMapInfo e, vec2 uv) {
  uint x = min(uint(max(uv.x, 0.0f) * float(e.width)), e.width - 1u);
  uint y = min(uint(max(uv.y, 0.0f) * float(e.height)), e.height - 1u);
  return y * e.width + x;
}

// Solid angle (sr) of one texel of row `row`: (2 pi / width) (cos theta0 - cos theta1) for the
// row's band [theta0, theta1] = [pi row / height, pi (row + 1) / height], written as
// 2 sin(mid) sin(half width), with the mid angle measured from the nearer pole so that it stays
// accurate at both poles. The texels sum to 4 pi.
RT_FN float environmentTexelSolidAngle(uint width, uint height, uint row) {
  float bandHeight = kPi / float(height);
  uint rowFromPole = min(row, height - 1u - row);
  return (kTwoPi / float(width)) * 2.0f * sin(bandHeight * (float(rowFromPole) + 0.5f)) * sin(0.5f * bandHeight);
}

// The four texels and weights of a bilinear lookup at uv, texel centres at (x + 1/2, y + 1/2) /
// size, wrapping in u and clamped in v: what a sampler with addressModeU = REPEAT,
// addressModeV = CLAMP_TO_EDGE and linear filtering computes (up to its weight precision).
struct EnvironmentBilinearTaps {
  uint texel00;  // (x0, y0)
  uint texel10;  // (x1, y0)
  uint texel01;  // (x0, y1)
  uint texel11;  // (x1, y1)
  float weight00;
  float weight10;
  float weight01;
  float weight11;
};

RT_FN EnvironmentBilinearTaps environmentBilinearTaps(EnvironmentMapInfo e, vec2 uv) {
  float px = fract(uv.x) * float(e.width) - 0.5f;  // in [-1/2, width - 1/2)
  float py = uv.y * float(e.height) - 0.5f;
  float fx = floor(px);
  float fy = floor(py);
  float ax = px - fx;  // weight of the right column
  float ay = py - fy;  // weight of the lower row
  int ix = int(fx);
  if (ix < 0) ix += int(e.width);  // left of the first centre: the last column
  uint x0 = uint(ix);
  uint x1 = x0 + 1u == e.width ? 0u : x0 + 1u;
  uint y0 = uint(clamp(int(fy), 0, int(e.height) - 1));
  uint y1 = uint(clamp(int(fy) + 1, 0, int(e.height) - 1));
  EnvironmentBilinearTaps t;
  t.texel00 = y0 * e.width + x0;
  t.texel10 = y0 * e.width + x1;
  t.texel01 = y1 * e.width + x0;
  t.texel11 = y1 * e.width + x1;
  t.weight00 = (1.0f - ax) * (1.0f - ay);
  t.weight10 = ax * (1.0f - ay);
  t.weight01 = (1.0f - ax) * ay;
  t.weight11 = ax * ay;
  return t;
}

// The filtered radiance from the four tapped texel values, times the map's intensity.
RT_FN vec3 environmentBilinearRadiance(EnvironmentMapInfo e, EnvironmentBilinearTaps t, vec3 c00, vec3 c10, vec3 c01,
                                       vec3 c11) {
  return (c00 * t.weight00 + c10 * t.weight10 + c01 * t.weight01 + c11 * t.weight11) * e.intensity;
}

// The alias-table bucket (a texel index) for two uniform random numbers: column from u.x, row
// from u.y. Each bucket then has probability 1 / (width height) to within one part in
// 2^24 / max(width, height) with 24-bit random numbers (exactly for power-of-two sizes). One
// number for all width x height buckets would leave buckets unreachable past 2^24 texels, and
// below that give each bucket the floor or the ceiling of 2^24 / (width height) of the 2^24
// values: 3 or 4 for a 3000 x 1500 map, probabilities 25 % apart.
RT_FN uint environmentAliasBucket(EnvironmentMapInfo e, vec2 u) {
  return aliasBucket(u.y, e.height) * e.width + aliasBucket(u.x, e.width);
}

// Map coordinates uniform in solid angle within `texel`, from two uniform random numbers: the
// azimuth linear in u.x across the column, cos(theta) linear in u.y across the row's band
// (u = (0, 0) is the texel's top left corner). Rows are measured from the nearer pole
// (t = 1 - cos of the angle from that pole = 2 sin^2(angle / 2)), so the inversion
// angle = 2 asin(sqrt(t / 2)) keeps its precision in the polar rows.
RT_FN vec2 environmentUvInTexel(EnvironmentMapInfo e, uint texel, vec2 u) {
  uint x = texel % e.width;
  uint y = texel / e.width;
  bool north = 2u * y + 1u <= e.height;
  uint rowFromPole = north ? y : e.height - 1u - y;
  float bandHeight = kPi / float(e.height);
  float s0 = sin(0.5f * bandHeight * float(rowFromPole));
  float s1 = sin(0.5f * bandHeight * float(rowFromPole + 1u));
  float t = mix(2.0f * s0 * s0, 2.0f * s1 * s1, north ? u.y : 1.0f - u.y);  // u.y = 0: the top edge
  float vFromPole = 2.0f * asin(min(sqrt(0.5f * t), 1.0f)) * kInvPi;
  // Rounding must not move v out of the row's closed range.
  float vLow = float(rowFromPole) / float(e.height);
  float vHigh = float(rowFromPole + 1u) / float(e.height);
  vFromPole = clamp(vFromPole, vLow, vHigh);
  float v = north ? vFromPole : 1.0f - vFromPole;
  return vec2((float(x) + u.x) / float(e.width), v);
}

// Solid-angle density (1/sr) of a direction inside `texel`, given the texel's selection
// probability P_i (its AliasEntry's pdf): P_i / Omega_i. Zero for texels that are never drawn.
RT_FN float environmentPdfFromTexel(EnvironmentMapInfo e, uint texel, float texelProbability) {
  return texelProbability / environmentTexelSolidAngle(e.width, e.height, texel / e.width);
}

RT_END_NAMESPACE
#endif
