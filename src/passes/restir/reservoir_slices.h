// Which reservoir slice (a pixelCount-long part of the reservoir buffer) each direct-lighting
// stage reads and writes in a frame, using as few slices as the stages need at once: a slice is
// reused as soon as nothing later in the frame (or next frame's temporal reuse) reads it. Plain
// C++ so the unit tests check it (tests/unit/test_reservoir_slices.cpp).
//
// What each stage needs: initial sampling writes a slice; temporal reuse reads it at its own
// pixel only and last frame's history at the reprojected pixel, so it may write its output over
// the initial slice (each pixel reads before it writes) unless the initial reservoirs are needed
// later (the boiling filter restores them; shade's debug AOV reads them); each spatial
// iteration reads its input at neighbours, so it writes elsewhere, and last frame's history is
// free again once temporal reuse ran. With the defaults (temporal + one spatial iteration, no
// boiling filter, no debug AOV) that is two slices where five were allocated before.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "passes/restir/restir_io.h"

namespace restir::passes {

struct ReservoirSlicePlan {
  static constexpr uint32_t kNone = shared::kNoReservoirSlice;  // no slice (also what the shaders test for)
  static constexpr uint32_t kMaxSpatialIterations = 8;  // DirectLightingSettings::kMaxSpatialIterations
  uint32_t initial = 0;                                 // initial sampling's output
  uint32_t temporal = kNone;                            // temporal reuse's output (and the boiling filter's, in place)
  std::array<uint32_t, kMaxSpatialIterations> spatial{};  // spatial iteration i's output
  uint32_t spatialIterations = 0;
  uint32_t shade = 0;        // what shade reads: the last stage's output
  uint32_t nextHistory = 0;  // what next frame's temporal reuse reads
  uint32_t slices = 0;       // slices the frame needs (highest index used + 1)
};

// `history`: the slice last frame left for temporal reuse (kNone: none; it is kept until
// temporal reuse has read it). `keepInitial`: a stage after temporal reuse reads the initial
// reservoirs. `feedback`: the spatial output, not the temporal one, is next frame's history.
inline ReservoirSlicePlan planReservoirSlices(uint32_t history, bool temporal, bool keepInitial,
                                              uint32_t spatialIterations, bool feedback) {
  ReservoirSlicePlan plan;
  constexpr uint32_t kNone = ReservoirSlicePlan::kNone;
  std::array<bool, 2 + ReservoirSlicePlan::kMaxSpatialIterations> busy{};
  auto take = [&] {
    uint32_t s = 0;
    while (busy[s]) ++s;
    busy[s] = true;
    plan.slices = std::max(plan.slices, s + 1);
    return s;
  };
  if (temporal && history != kNone && history < busy.size()) {
    busy[history] = true;
    plan.slices = history + 1;
  }
  plan.initial = take();
  uint32_t current = plan.initial;
  if (temporal) {
    plan.temporal = keepInitial ? take() : plan.initial;
    current = plan.temporal;
    if (history != kNone && history < busy.size()) busy[history] = false;  // read by now
  }
  plan.spatialIterations = std::min(spatialIterations, ReservoirSlicePlan::kMaxSpatialIterations);
  for (uint32_t i = 0; i < plan.spatialIterations; ++i) {
    const uint32_t out = take();
    // The input is free after this iteration unless shade or next frame still reads it.
    const bool neededLater = (keepInitial && current == plan.initial) || (temporal && !feedback && current == plan.temporal);
    if (!neededLater) busy[current] = false;
    plan.spatial[i] = out;
    current = out;
  }
  plan.shade = current;
  plan.nextHistory = temporal ? (feedback && plan.spatialIterations > 0 ? current : plan.temporal) : kNone;
  return plan;
}

// The slices a run with these settings needs in every frame, whichever slice its history is in:
// the fixed point of "the most any history slot below the count asks for". Allocating this many
// up front means the buffer never grows (and drops the history) on the second frame.
inline uint32_t reservoirSlicesNeeded(bool temporal, bool keepInitial, uint32_t spatialIterations, bool feedback) {
  uint32_t count = planReservoirSlices(ReservoirSlicePlan::kNone, temporal, keepInitial, spatialIterations, feedback).slices;
  if (!temporal) return count;
  for (;;) {
    uint32_t most = count;
    for (uint32_t h = 0; h < count; ++h) {
      most = std::max(most, planReservoirSlices(h, temporal, keepInitial, spatialIterations, feedback).slices);
    }
    if (most == count) return count;
    count = most;
  }
}

}  // namespace restir::passes
