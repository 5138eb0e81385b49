// What `--aov` selects: the beauty image or one G-buffer or pass channel, with its names.
#pragma once

#include "core/settings.h"
#include "render/pass.h"

namespace restir::render {

enum class Aov {
  Color, Position, Albedo, Normal, GeoNormal, Roughness, Metalness, Depth, Motion, Emission,
  Direct,      // direct lighting of the last frame (no emission, not accumulated)
  Shadowed,    // white where the pixel's chosen light sample is occluded
  ReservoirM,  // the final reservoir's confidence M
  ReservoirW,  // the final reservoir's contribution weight W
  Indirect,    // indirect lighting of the last frame (paths of 2+ reflections; not accumulated)
  Variance,    // SVGF's luminance variance (demodulated, before the a-trous levels); black without SVGF
  Denoised,    // the denoiser's output lighting (no emission); the raw lighting with --denoise none
  GiReservoirM,       // ReSTIR GI: the final GI reservoir's confidence M (black unless --indirect restir-gi ran)
  GiReservoirW,       // ReSTIR GI: the final GI reservoir's contribution weight W (solid angle)
  GiSampleDistance,   // ReSTIR GI: reconnection length |x_s - x_v| of the final sample (world units; 0 = none)
  GiSampleRadiance,   // ReSTIR GI: Rec. 709 luminance of the final sample's cached L_o(x_s) (0 = none)
};

inline constexpr settings::Choice<Aov> kAovChoices[] = {
    {"color", Aov::Color},         {"position", Aov::Position},       {"albedo", Aov::Albedo},
    {"normal", Aov::Normal},       {"geonormal", Aov::GeoNormal},     {"roughness", Aov::Roughness},
    {"metalness", Aov::Metalness}, {"depth", Aov::Depth},             {"motion", Aov::Motion},
    {"emission", Aov::Emission},   {"direct", Aov::Direct},           {"shadowed", Aov::Shadowed},
    {"reservoir-m", Aov::ReservoirM}, {"reservoir-w", Aov::ReservoirW}, {"indirect", Aov::Indirect},
    {"variance", Aov::Variance},   {"denoised", Aov::Denoised},
    {"gi-reservoir-m", Aov::GiReservoirM}, {"gi-reservoir-w", Aov::GiReservoirW},
    {"gi-sample-distance", Aov::GiSampleDistance}, {"gi-sample-radiance", Aov::GiSampleRadiance},
};

// AOVs that hold radiance (colour, emission, direct, indirect, denoised): PNGs and the viewer
// tone-map them (ACES, sRGB); albedo is sRGB-encoded as it is; the rest go through displayAov.
inline bool isRadianceAov(Aov aov) {
  return aov == Aov::Color || aov == Aov::Emission || aov == Aov::Direct || aov == Aov::Indirect ||
         aov == Aov::Denoised;
}

// The channel of DirectLightingPass::debugImage an AOV reads (x shadowed, y M, z W), or -1.
inline int directDebugChannel(Aov aov) {
  return aov == Aov::Shadowed ? 0 : aov == Aov::ReservoirM ? 1 : aov == Aov::ReservoirW ? 2 : -1;
}

// The channel of RestirGiPass::debugImage an AOV reads (x M, y W, z sample distance, w L_o's
// luminance), or -1.
inline int giDebugChannel(Aov aov) {
  return aov == Aov::GiReservoirM       ? 0
         : aov == Aov::GiReservoirW     ? 1
         : aov == Aov::GiSampleDistance ? 2
         : aov == Aov::GiSampleRadiance ? 3
                                        : -1;
}

// The AOV-only images a renderer needs so that `aov` can be read back (render::AovImages): none
// for the beauty image and the G-buffer channels.
inline AovImages aovImagesFor(Aov aov) {
  AovImages a = AovImages::none();
  a.direct = aov == Aov::Direct;
  a.indirect = aov == Aov::Indirect;
  a.directDebug = directDebugChannel(aov) >= 0;
  a.giDebug = giDebugChannel(aov) >= 0;
  a.variance = aov == Aov::Variance;
  return a;
}

}  // namespace restir::render
