// Indirect-lighting settings (RendererSettings::indirect; the reference mode uses `bounces` and
// `rrStart` too), declared once in visit() (core/settings.h). `mode` picks which pass traces the
// paths of 2+ reflections: the path tracer (passes/indirect) or ReSTIR GI (passes/restir_gi).
#pragma once

#include <cstdint>

#include "core/settings.h"

namespace restir::passes {

enum class IndirectMode {
  Off,       // no paths of 2+ reflections
  Path,      // one path per pixel per frame (IndirectPass)
  RestirGi,  // the same paths' first bounce resampled through GI reservoirs (RestirGiPass)
};
// "path" before its alias "on" (kept for scripts and tests that say --indirect on|off), so
// formatChoice prints "path".
inline constexpr settings::Choice<IndirectMode> kIndirectModeChoices[] = {{"off", IndirectMode::Off},
                                                                          {"path", IndirectMode::Path},
                                                                          {"on", IndirectMode::Path},
                                                                          {"restir-gi", IndirectMode::RestirGi}};

struct IndirectSettings {
  IndirectMode mode = IndirectMode::RestirGi;  // docs/quality.md, "The GI boiling filter": 8-286 x the path tracer at equal time
  uint32_t bounces = 3;     // longest path in reflections, direct lighting included (1 = no indirect)
  uint32_t candidates = 4;  // RIS candidates of each next-event estimate
  uint32_t rrStart = 2;     // Russian roulette when continuing from the vertex of this reflection on
  float clamp = 0.0f;       // firefly clamp of each contribution's largest channel; 0 = off (unbiased)

  // Whether any pass traces paths of 2+ reflections (then the direct pass's light samples are
  // combined with the first BRDF ray by MIS), and which one.
  bool active() const { return mode != IndirectMode::Off && bounces > 1; }
  bool pathActive() const { return mode == IndirectMode::Path && bounces > 1; }
  bool restirGiActive() const { return mode == IndirectMode::RestirGi && bounces > 1; }

  bool operator==(const IndirectSettings&) const = default;

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(mode, {"indirect", "Indirect lighting (paths of 2 or more reflections): off, path (one path per pixel; "
                         "'on' is an alias) or restir-gi (ReSTIR GI: the paths' first bounce resampled in time and space)"},
      settings::Choices<IndirectMode>(kIndirectModeChoices));
    v(bounces, {"bounces", "Longest path in reflections, direct lighting included (1 = direct only; pbrt's maxdepth)",
                "reflections"},
      Range<uint32_t>{1, 64});
    v(candidates, {"indirect-candidates", "RIS light candidates of each indirect next-event estimate"},
      Range<uint32_t>{1, 256});
    v(rrStart, {"rr-start", "Russian roulette on the path throughput when continuing from this reflection on"},
      Range<uint32_t>{2, 1000});
    v(clamp, {"clamp", "Clamp each indirect contribution's largest channel to this (0 = off)", "radiance"},
      Range<float>{0.0f, 1e30f});
  }
};

}  // namespace restir::passes
