// Warps from uniform random numbers to the sampling domains restir uses, each with its pdf.
#ifndef RESTIR_SAMPLING_H
#define RESTIR_SAMPLING_H
#include "math_constants.h"

RT_BEGIN_NAMESPACE

// Barycentrics (b0, b1, b2) uniform by area on a triangle (pbrt-v4 SampleUniformTriangle's
// square-root mapping, Osada et al. 2002 eq. 1): b0 = 1 - sqrt(u0), b1 = u1 sqrt(u0).
RT_FN vec3 sampleTriangleBarycentrics(vec2 u) {
  float su = sqrt(u.x);
  float b0 = 1.0f - su;
  float b1 = u.y * su;
  return vec3(b0, b1, 1.0f - b0 - b1);
}

// A direction uniform on the unit sphere (pdf 1 / (4 pi) in solid angle; pbrt-v4
// SampleUniformSphere): z = 1 - 2 u.x, phi = 2 pi u.y.
RT_FN vec3 sampleUniformSphere(vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = sqrt(max(0.0f, 1.0f - z * z));
  float phi = kTwoPi * u.y;
  return vec3(r * cos(phi), r * sin(phi), z);
}

// An orthonormal basis around unit n (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited", listing 3).
RT_FN void orthonormalBasis(vec3 n, RT_OUT(vec3) t, RT_OUT(vec3) b) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z);
  float c = n.x * n.y * a;
  t = vec3(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
  b = vec3(c, s + n.y * n.y * a, -n.y);
}

RT_END_NAMESPACE
#endif
