// Denoiser interface shared by bilateral_pass.cpp, svgf_pass.cpp and their compute shaders:
// bindings, workgroup size and push constants (the G-buffer sets: shared/bindings.h).
#ifndef RESTIR_DENOISE_IO_H
#define RESTIR_DENOISE_IO_H
#include "shared/shared_defs.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kDenoiseGroupSize = 8u;  // 8x8 threads per workgroup

// ---- Joint bilateral (bilateral.comp), set kSetPass ----
RT_CONST uint kBilateralBindingInput = 0u;   // rgba16f: noisy lighting (composite_io.h's lighting image)
RT_CONST uint kBilateralBindingOutput = 1u;  // rgba16f: filtered lighting, a = 1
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
RT_CONST uint kSvgfBindingLighting = 0u;      // rgba16f: noisy lighting of this frame (render::FrameImages::lighting); SVGF
                                              // then uses it as scratch: the integrated colour, and the even a-trous levels' output
RT_CONST uint kSvgfBindingPrevColor = 1u;     // rgba16f: last frame's colour history (rgb demodulated first a-trous output, a history length)
RT_CONST uint kSvgfBindingPrevMoments = 2u;   // rg16f: last frame's luminance moments (x mu_1, y sigma: shared/denoise.h momentsToStorage)
RT_CONST uint kSvgfBindingMoments = 3u;       // rg16f: this frame's moments, same layout
RT_CONST uint kSvgfBindingIntegrated = 4u;    // rgba16f: temporally integrated demodulated colour, a history length: the
                                              // lighting image, written in place (each pixel reads its lighting first)
RT_CONST uint kSvgfBindingVariance = 5u;      // rgba32f: x luminance variance (Section 4.2), y history length (the `variance`
                                              // AOV; a 1 x 1 placeholder unless asked for)
RT_CONST uint kSvgfBindingAtrousIn = 6u;      // rgba16f: a-trous input, rgb demodulated colour, a variance
RT_CONST uint kSvgfBindingAtrousOut = 7u;     // rgba16f: a-trous output, same layout; the last level's is the denoised
                                              // lighting (modulated by albedo, a = 1)
RT_CONST uint kSvgfBindingColor = 8u;         // rgba16f: this frame's colour history, written by level 0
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
  uint lastIteration;      // a-trous: 1 = write the output multiplied by albedo (the denoised lighting)
  uint spatialHistory;     // variance: below this history length, estimate spatially over 7x7 (4)
};

RT_END_NAMESPACE
#endif
