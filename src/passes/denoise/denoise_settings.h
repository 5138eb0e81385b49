// Denoiser settings (RendererSettings::denoise), declared once in visit() (core/settings.h).
#pragma once

#include <cstdint>

#include "core/settings.h"
#include "passes/denoise/denoise_io.h"

namespace restir::passes {

enum class DenoiseMode {
  None,       // the lighting image goes to composite as it is
  Bilateral,  // joint bilateral filter (bilateral_pass.h)
  Svgf,       // spatiotemporal variance-guided filter (svgf_pass.h)
};
inline constexpr settings::Choice<DenoiseMode> kDenoiseModeChoices[] = {
    {"none", DenoiseMode::None}, {"bilateral", DenoiseMode::Bilateral}, {"svgf", DenoiseMode::Svgf}};

struct BilateralSettings {
  uint32_t radius = 3;         // window half-width, pixels ((2 r + 1)^2 taps), at most kBilateralMaxRadius
  float sigmaSpatial = 2.0f;   // Gaussian of the pixel distance, pixels
  float sigmaPosition = 0.02f; // Gaussian of the world distance, fraction of the centre's linear depth
  float normalPower = 32.0f;   // exponent of max(0, n . nq); 0 ignores normals
  bool demodulate = true;      // filter lighting / albedo (textures stay sharp)

  bool operator==(const BilateralSettings&) const = default;

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(radius, {"bilateral-radius", "Bilateral: window half-width ((2r+1)^2 taps)", "px"},
      Range<uint32_t>{0, shared::kBilateralMaxRadius});
    v(sigmaSpatial, {"bilateral-sigma-spatial", "Bilateral: Gaussian sigma of the pixel distance", "px"},
      Range<float>{0.0f, 1e3f});
    v(sigmaPosition, {"bilateral-sigma-position", "Bilateral: Gaussian sigma of the world-space distance, relative to "
                                                  "the pixel's linear depth (0.02 = 2 % of the depth)"},
      Range<float>{0.0f, 1e3f});
    v(normalPower, {"bilateral-normal-power", "Bilateral: exponent of max(0, n.nq); 0 ignores normals"},
      Range<float>{0.0f, 1e4f});
    v(demodulate, {"bilateral-demodulate", "Bilateral: filter lighting divided by albedo (textures stay sharp)"});
  }
};

// SVGF (Schied et al. 2017); defaults are the paper's.
struct SvgfSettings {
  float temporalAlpha = 0.2f;     // alpha of Eq. 1 for colour
  float momentsAlpha = 0.2f;      // alpha for the luminance moments
  float maxHistory = 32.0f;       // frames
  uint32_t iterations = 5;        // a-trous levels (step 2^i), at least 1
  float sigmaDepth = 1.0f;        // sigma_z (Eq. 3)
  float normalPower = 128.0f;     // sigma_n (Eq. 4)
  float sigmaLuminance = 4.0f;    // sigma_l (Eq. 5)
  float depthTolerance = 0.1f;    // reprojection: relative depth difference that rejects history
  float normalToleranceDegrees = 25.0f;  // reprojection: normal difference that rejects history

  bool operator==(const SvgfSettings&) const = default;

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(temporalAlpha, {"svgf-alpha", "SVGF: temporal blend factor of colour (Eq. 1)"}, Range<float>{0.0f, 1.0f});
    v(momentsAlpha, {"svgf-moments-alpha", "SVGF: temporal blend factor of the luminance moments"},
      Range<float>{0.0f, 1.0f});
    v(maxHistory, {"svgf-max-history", "SVGF: longest colour/moments history (1 / alpha floor)", "frames"},
      Range<float>{1.0f, 256.0f});
    v(iterations, {"svgf-iterations", "SVGF: a-trous levels (step 2^i)"}, Range<uint32_t>{1, shared::kSvgfMaxIterations});
    v(sigmaDepth, {"svgf-sigma-depth", "SVGF: sigma_z of the depth edge-stopping (Eq. 3)"}, Range<float>{0.0f, 1e4f});
    v(normalPower, {"svgf-normal-power", "SVGF: sigma_n, exponent of the normal edge-stopping (Eq. 4)"},
      Range<float>{0.0f, 1e4f});
    v(sigmaLuminance, {"svgf-sigma-luminance", "SVGF: sigma_l of the luminance edge-stopping (Eq. 5)"},
      Range<float>{0.0f, 1e4f});
    v(depthTolerance, {"reprojection-depth-tolerance", "SVGF and --accumulate reprojection: relative depth difference "
                                                       "that rejects history (0.1 = 10 %)"},
      Range<float>{0.0f, 1e6f});
    v(normalToleranceDegrees, {"reprojection-normal-tolerance", "SVGF and --accumulate reprojection: normal difference "
                                                                "that rejects history", "degrees"},
      Range<float>{0.0f, 180.0f});
  }
};

struct DenoiseSettings {
  DenoiseMode mode = DenoiseMode::None;
  BilateralSettings bilateral;
  SvgfSettings svgf;
  // Camera cut: SVGF history is dropped when the camera moves by more than cutDistance x the
  // scene's bounding-box diagonal, or turns by more than cutAngleDegrees, between two frames.
  float cutDistance = 0.25f;
  float cutAngleDegrees = 30.0f;

  bool operator==(const DenoiseSettings&) const = default;

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(mode, {"denoise", "Denoiser of the lighting before composite: none, bilateral (joint bilateral), svgf "
                        "(spatiotemporal variance-guided filtering)"},
      settings::Choices<DenoiseMode>(kDenoiseModeChoices));
    v.group("bilateral", "Bilateral", bilateral);
    v.group("svgf", "SVGF", svgf);
    v(cutDistance, {"cut-distance", "Camera cut (history dropped): camera moved more than this x the scene's "
                                    "bounding-box diagonal between two frames"},
      Range<float>{0.0f, 1e6f});
    v(cutAngleDegrees, {"cut-angle", "Camera cut (history dropped): camera turned more than this between two frames",
                        "degrees"},
      Range<float>{0.0f, 180.0f});
  }
};

}  // namespace restir::passes
