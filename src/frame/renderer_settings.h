// Everything the Renderer's frame depends on, declared once in visit() (core/settings.h): the
// image size, primary-ray jitter, accumulation, the mode, and each pass's settings group.
#pragma once

#include <cstdint>

#include "core/settings.h"
#include "passes/denoise/denoise_settings.h"
#include "passes/indirect/indirect_settings.h"
#include "passes/restir/direct_lighting_settings.h"
#include "passes/restir_gi/restir_gi_settings.h"
#include "passes/trace_only/trace_only_settings.h"

namespace restir::render {

// realtime: G-buffer, direct lighting, indirect, denoise, composite. reference: the unbiased
// progressive path tracer (passes/reference), each frame adding a batch of samples per pixel.
enum class RenderMode { Realtime, Reference };
inline constexpr settings::Choice<RenderMode> kRenderModeChoices[] = {{"realtime", RenderMode::Realtime},
                                                                     {"reference", RenderMode::Reference}};

struct RendererSettings {
  uint32_t width = 256;
  uint32_t height = 256;
  bool jitter = false;  // sub-pixel jitter of primary rays (a per-frame R2 sequence); off = pixel centres
  bool accumulate = false;  // running mean of frames while camera and scene stay still, and
                            // reprojected exponential accumulation while they move
  float historyWeight = 0.8f;  // accumulation while moving: weight of the reprojected history
                               // (0 = none; the frame weight settles at 1 - historyWeight)
  RenderMode mode = RenderMode::Realtime;
  uint32_t seed = 0;  // hashed into the path tracers' random streams
  passes::TraceOnly traceOnly = passes::TraceOnly::Off;  // bare traces instead of lighting (bench limits)
  passes::DirectLightingSettings direct;
  passes::IndirectSettings indirect;  // paths of 2 .. indirect.bounces reflections (also the reference's bounces)
  passes::RestirGiSettings restirGi;  // reuse of those paths' first bounce while indirect.mode is restir-gi
  passes::DenoiseSettings denoise;    // filter of the lighting image before composite

  bool operator==(const RendererSettings&) const = default;

  template <typename V>
  void visit(V& v) {
    using settings::Apply;
    using settings::Range;
    v(width, {"width", "Image width", "px", Apply::Resize}, Range<uint32_t>{1, 16384});
    v(height, {"height", "Image height", "px", Apply::Resize}, Range<uint32_t>{1, 16384});
    v(mode, {"mode", "realtime (G-buffer, direct, indirect, denoise, composite) or reference (unbiased progressive "
                     "path tracer: --spp samples per pixel, --bounces, --lambert, --seed)"},
      settings::Choices<RenderMode>(kRenderModeChoices));
    v(jitter, {"jitter", "Jitter primary rays within each pixel (R2 sequence); off = pixel centres"});
    v(accumulate, {"accumulate", "Accumulate frames: a running mean while camera and scene are still, reprojected "
                                 "exponential accumulation (--history-weight) while they move"});
    v(historyWeight, {"history-weight", "--accumulate while moving: weight of the reprojected history (0 = restart "
                                        "every frame; a frame's weight settles at 1 - w)"},
      Range<float>{0.0f, 0.99f});
    v(seed, {"seed", "Seed of the path tracers' random streams (same seed, same image)"},
      Range<uint32_t>{0, UINT32_MAX});
    v(traceOnly, {"trace-only", "Trace only bare rays of one kind after the G-buffer (no lighting), to measure what "
                                "the hardware does with this scene: primary, shadow or random (bounce) rays"},
      settings::Choices<passes::TraceOnly>(passes::kTraceOnlyChoices));
    v.group("direct", "Direct lighting (ReSTIR)", direct);
    v.group("indirect", "Indirect lighting", indirect);
    v.group("restir-gi", "Indirect lighting (ReSTIR GI)", restirGi);
    v.group("denoise", "Denoise", denoise);
  }
};

}  // namespace restir::render
