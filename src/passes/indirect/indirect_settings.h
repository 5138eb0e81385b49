// Indirect-lighting settings (RendererSettings::indirect; the reference mode uses `bounces` and
// `rrStart` too), declared once in visit() (core/settings.h).
#pragma once

#include <cstdint>

#include "core/settings.h"

namespace restir::passes {

struct IndirectSettings {
  bool enabled = true;
  uint32_t bounces = 3;     // longest path in reflections, direct lighting included (1 = no indirect)
  uint32_t candidates = 4;  // RIS candidates of each next-event estimate
  uint32_t rrStart = 2;     // Russian roulette when continuing from the vertex of this reflection on
  float clamp = 0.0f;       // firefly clamp of each contribution's largest channel; 0 = off (unbiased)

  bool active() const { return enabled && bounces > 1; }

  bool operator==(const IndirectSettings&) const = default;

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(enabled, {"indirect", "Indirect lighting (paths of 2 or more reflections)"});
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
