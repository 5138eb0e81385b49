// Denoiser maths shared by the bilateral and SVGF compute shaders (src/passes/denoise/) and the
// CPU unit tests (tests/unit/test_shared_denoise.cpp): kernels, luminance, albedo demodulation
// and the edge-stopping functions of Schied et al. 2017, "Spatiotemporal Variance-Guided
// Filtering" (HPG 2017), here "SVGF".
#ifndef RESTIR_SHARED_DENOISE_H
#define RESTIR_SHARED_DENOISE_H

#include "shared/math_constants.h"  // luminance
#include "shared/shared_defs.h"

RT_BEGIN_NAMESPACE

// Smallest albedo a pixel is demodulated by (per channel): keeps black surfaces finite.
RT_CONST float kDemodulationEpsilon = 0.01f;
// Added to the denominators of the SVGF edge-stopping exponents (the paper's epsilon).
RT_CONST float kEdgeStopEpsilon = 1e-4f;

// The albedo the lighting is divided by before filtering and multiplied by afterwards, so that
// texture detail is not blurred. glTF's metallic F0 is the base colour, so the base colour is
// the specular albedo of metals and the diffuse albedo of dielectrics: one demodulation by
// max(baseColor, epsilon) serves both (the untinted 4 % dielectric specular is divided and
// multiplied back by the same factor, which is exact wherever the albedo is constant).
RT_FN vec3 demodulationAlbedo(vec3 baseColor) { return max(baseColor, vec3(kDemodulationEpsilon)); }

// One tap of the 1D B3-spline kernel (1, 4, 6, 4, 1) / 16 of the a-trous wavelet transform
// (SVGF Section 4.3; Dammertz et al. 2010); offset in -2..2, 0 outside.
RT_FN float b3SplineWeight(int offset) {
  int a = offset < 0 ? -offset : offset;
  if (a == 0) return 0.375f;
  if (a == 1) return 0.25f;
  if (a == 2) return 0.0625f;
  return 0.0f;
}

// One tap of the 1D Gaussian (1, 2, 1) / 4 that SVGF prefilters the variance with (Section 4.3,
// g_3x3); offset in -1..1, 0 outside.
RT_FN float gaussian3Weight(int offset) {
  int a = offset < 0 ? -offset : offset;
  if (a == 0) return 0.5f;
  if (a == 1) return 0.25f;
  return 0.0f;
}

// exp(-d^2 / (2 sigma^2)): the bilateral filter's spatial and position terms. sigma <= 0 keeps
// only d = 0 (a weight of 1 there, 0 elsewhere).
RT_FN float gaussianWeight(float distanceSquared, float sigma) {
  if (sigma <= 0.0f) return distanceSquared <= 0.0f ? 1.0f : 0.0f;
  return exp(-distanceSquared / (2.0f * sigma * sigma));
}

// max(0, n . nq)^power for unit normals: the bilateral normal term, and SVGF's w_n (Eq. 4,
// sigma_n = power = 128).
RT_FN float normalWeight(vec3 n, vec3 nq, float power) {
  float c = max(0.0f, dot(n, nq));
  return power <= 0.0f ? 1.0f : pow(c, power);
}

// SVGF's w_z (Eq. 3): exp(-|z(p) - z(q)| / (sigma_z |grad z(p) . (p - q)| + epsilon)), with
// `depthChangeEstimate` = |grad z(p) . (p - q)| (the depth change a plane through p would have
// at q) and sigma_z = 1 in the paper. The result is 1 when z(q) = z(p).
RT_FN float svgfDepthWeight(float z, float zq, float depthChangeEstimate, float sigmaZ) {
  return exp(-abs(z - zq) / (sigmaZ * depthChangeEstimate + kEdgeStopEpsilon));
}

// SVGF's w_l (Eq. 5): exp(-|l(p) - l(q)| / (sigma_l sqrt(g_3x3(Var(l(p)))) + epsilon)), with
// `stdDev` the square root of the prefiltered variance and sigma_l = 4 in the paper.
RT_FN float svgfLuminanceWeight(float l, float lq, float stdDev, float sigmaL) {
  return exp(-abs(l - lq) / (sigmaL * stdDev + kEdgeStopEpsilon));
}

// The temporal blend factor of SVGF Eq. 1 (C_i = alpha C_i' + (1 - alpha) C_{i-1}): alpha = 0.2
// in the paper, raised to 1 / historyLength while the history is short so that the first frames
// are an unweighted mean rather than biased towards the (reset) history.
RT_FN float temporalAlpha(float historyLength, float minAlpha) {
  return max(minAlpha, 1.0f / max(historyLength, 1.0f));
}

// Luminance variance from the first and second raw moments, sigma^2 = mu_2 - mu_1^2 (Section
// 4.2), never negative.
RT_FN float varianceFromMoments(float mu1, float mu2) { return max(0.0f, mu2 - mu1 * mu1); }

// Storage form of the moments (SVGF's rg16f moment images, 4 bytes a pixel): mu_1 and the
// standard deviation sigma = sqrt(mu_2 - mu_1^2) instead of mu_2. Stored as half floats, mu_2 -
// mu_1^2 would cancel: a pixel of luminance 100 and variance 1e-2 differs from mu_1^2 in the
// sixth digit of mu_2, below a half's eleven bits. Unpacking rebuilds mu_2 = sigma^2 + mu_1^2
// from the rounded mu_1 itself, so the variance comes back to the half's relative precision
// (2^-11 of sigma) whatever mu_1 is, and blending and filtering still work on raw moments in
// fp32 registers. sigma rather than the variance keeps dark pixels out of the half's subnormals
// (a variance of 1e-6 is a sigma of 1e-3). Both are clamped to the largest finite half.
RT_FN vec2 momentsToStorage(vec2 mu) {
  float sigma = sqrt(varianceFromMoments(mu.x, mu.y));
  return vec2(clamp(mu.x, -kHalfMax, kHalfMax), min(sigma, kHalfMax));
}
RT_FN vec2 momentsFromStorage(vec2 stored) { return vec2(stored.x, stored.y * stored.y + stored.x * stored.x); }

RT_END_NAMESPACE

#endif  // RESTIR_SHARED_DENOISE_H
