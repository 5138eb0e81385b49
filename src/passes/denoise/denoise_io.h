// Denoiser interface shared by bilateral_pass.cpp, svgf_pass.cpp and their compute shaders:
// bindings, workgroup size and push constants (the G-buffer sets: shared/bindings.h).
#ifndef RESTIR_DENOISE_IO_H
#define RESTIR_DENOISE_IO_H
#include "shared/shared_defs.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kDenoiseGroupSize = 8u;  // 8x8 threads per workgroup

// ---- Joint bilateral (bilateral.comp), set kSetPass ----
RT_CONST uint kBilateralBindingInput = 0u;   // rgba32f: noisy lighting (composite_io.h's lighting image)
RT_CONST uint kBilateralBindingOutput = 1u;  // rgba32f: filtered lighting, a = 1
RT_CONST uint kBilateralMaxRadius = 16u;     // largest window half-width (pixels)

struct BilateralConstants {
  int radius;            // window half-width in pixels: (2 radius + 1)^2 taps
  float sigmaSpatial;    // Gaussian of the pixel distance, pixels
  float sigmaPosition;   // Gaussian of the world-space distance, as a fraction of the centre pixel's
                         // linear depth (0.02: 2 cm at 1 m, 20 cm at 10 m); 0 = same point only
  float normalPower;     // exponent of max(0, n . nq); 0 = normals ignored
  uint demodulate;       // 1: filter lighting / albedo and multiply back (denoise.h)
  uint pad0;
  uint pad1;
  uint pad2;
};

// ---- SVGF (svgf_*.comp), set kSetPass. Each binding's format is stated here once; svgf_pass.cpp
// creates the images with it and svgf_common.h declares them with the matching qualifier. ----
RT_CONST uint kSvgfBindingLighting = 0u;      // rgba32f: noisy lighting of this frame
RT_CONST uint kSvgfBindingPrevColor = 1u;     // rgba16f: last frame's colour history (demodulated, first a-trous output)
RT_CONST uint kSvgfBindingPrevMoments = 2u;   // rgba32f: last frame's moments (x mu_1, y mu_2, z history length)
RT_CONST uint kSvgfBindingMoments = 3u;       // rgba32f: this frame's moments, same layout
RT_CONST uint kSvgfBindingIntegrated = 4u;    // rgba16f: temporally integrated demodulated colour, a = 1
RT_CONST uint kSvgfBindingDepth = 5u;         // rgba32ui: the edge-stopping guide: x linear depth (float bits), y half2 |dz/dx| |dz/dy|, z octahedral normal (snorm16 x 2), w 1 if a surface
RT_CONST uint kSvgfBindingVariance = 6u;      // rgba32f: x luminance variance (Section 4.2), y history length (the `variance` AOV)
RT_CONST uint kSvgfBindingAtrousIn = 7u;      // rgba16f: a-trous input, rgb demodulated colour, a variance
RT_CONST uint kSvgfBindingAtrousOut = 8u;     // rgba16f: a-trous output, same layout
RT_CONST uint kSvgfBindingOutput = 9u;        // rgba32f: the denoised lighting (last iteration, modulated by albedo)
RT_CONST uint kSvgfMaxIterations = 8u;        // a-trous levels at most

struct SvgfConstants {
  float temporalAlpha;     // minimum colour blend factor alpha of Eq. 1 (0.2)
  float momentsAlpha;      // minimum moments blend factor (0.2)
  float maxHistory;        // history length is clamped to this (frames)
  uint historyValid;       // 0: ignore the previous frame (first frame, resize, camera cut)
  float depthTolerance;    // reprojection: reject when |z - z_prev| > depthTolerance x z (0.1 = 10 %)
  float normalTolerance;   // reprojection: reject when dot(n, n_prev) < this (cosine)
  float sigmaDepth;        // sigma_z of Eq. 3 (1)
  float normalPower;       // sigma_n of Eq. 4 (128)
  float sigmaLuminance;    // sigma_l of Eq. 5 (4)
  int stepSize;            // a-trous: 2^i pixels between taps
  uint lastIteration;      // a-trous: 1 = also write the output, multiplied by albedo
  uint spatialHistory;     // variance: below this history length, estimate spatially over 7x7 (4)
};

RT_END_NAMESPACE
#endif
