// The direct-lighting reservoir slice plan (passes/restir/reservoir_slices.h), replayed over
// frames for every combination of the settings that shape it: no stage writes a slice that an
// earlier-planned reader still needs (this frame's later stages, or next frame's temporal
// reuse), and the defaults need two slices.
#include <gtest/gtest.h>

#include <set>

#include "passes/restir/reservoir_slices.h"

namespace restir::passes {
namespace {

using Plan = ReservoirSlicePlan;

// Replays the stages of one frame on per-slice contents ("whose reservoirs a slice holds") and
// checks that every read finds what it expects.
struct Replay {
  std::vector<int> content = std::vector<int>(16, -1);  // stage id per slice; -1: nothing
  enum { kInitial = 0, kTemporal = 1, kHistory = 2, kSpatial = 10 };

  void frame(const Plan& p, uint32_t history, bool temporal, bool keepInitial, uint32_t iterations, bool feedback) {
    if (temporal && history != Plan::kNone) {
      ASSERT_EQ(content[history], kHistory) << "history lost before the frame";
    }
    content[p.initial] = kInitial;
    if (temporal && history != Plan::kNone) {
      ASSERT_NE(p.initial, history) << "initial sampling overwrote the history";
      ASSERT_EQ(content[history], kHistory);
    }
    if (temporal) {
      ASSERT_EQ(content[p.initial], kInitial);
      if (history != Plan::kNone) {
        ASSERT_NE(p.temporal, history) << "temporal output over the history it reads";
      }
      content[p.temporal] = kTemporal;  // in place over the initial slice is fine: own-pixel reads
      if (keepInitial) {
        ASSERT_EQ(content[p.initial], kInitial) << "boiling filter / shade need the initial slice";
      }
    }
    int input = temporal ? kTemporal : kInitial;
    uint32_t inSlice = temporal ? p.temporal : p.initial;
    ASSERT_EQ(p.spatialIterations, iterations);
    for (uint32_t i = 0; i < p.spatialIterations; ++i) {
      ASSERT_EQ(content[inSlice], input) << "iteration " << i << " input lost";
      ASSERT_NE(p.spatial[i], inSlice) << "spatial reuse reads neighbours: it cannot write in place";
      content[p.spatial[i]] = kSpatial + int(i);
      input = kSpatial + int(i);
      inSlice = p.spatial[i];
    }
    ASSERT_EQ(p.shade, inSlice);
    ASSERT_EQ(content[p.shade], input) << "shade reads the last stage's output";
    if (keepInitial) {
      ASSERT_EQ(content[p.initial], kInitial) << "shade's debug AOV reads the initial slice";
    }
    if (temporal) {
      const int expected = feedback && iterations > 0 ? kSpatial + int(iterations) - 1 : kTemporal;
      ASSERT_EQ(content[p.nextHistory], expected) << "next frame's history";
      for (int& c : content) {
        if (c != expected) c = -1;
      }
      content[p.nextHistory] = kHistory;
    } else {
      ASSERT_EQ(p.nextHistory, Plan::kNone);
      for (int& c : content) c = -1;
    }
  }
};

TEST(ReservoirSlices, EveryStageFindsItsInputOverFrames) {
  for (int temporal = 0; temporal < 2; ++temporal) {
    for (int keep = 0; keep < 2; ++keep) {
      for (uint32_t iterations = 0; iterations <= 3; ++iterations) {
        for (int feedback = 0; feedback < 2; ++feedback) {
          Replay replay;
          uint32_t history = Plan::kNone;
          uint32_t most = 0;
          const uint32_t needed = reservoirSlicesNeeded(temporal, keep, iterations, feedback);
          for (int f = 0; f < 6; ++f) {
            const Plan p = planReservoirSlices(history, temporal, keep, iterations, feedback);
            SCOPED_TRACE(testing::Message() << "temporal " << temporal << " keepInitial " << keep << " iterations "
                                            << iterations << " feedback " << feedback << " frame " << f);
            replay.frame(p, history, temporal, keep, iterations, feedback);
            if (HasFatalFailure()) return;
            std::set<uint32_t> used = {p.initial, p.shade};
            if (temporal) used.insert(p.temporal);
            for (uint32_t i = 0; i < p.spatialIterations; ++i) used.insert(p.spatial[i]);
            for (uint32_t s : used) EXPECT_LT(s, p.slices);
            // What the pass allocates up front covers every frame: no growth (and lost history) later.
            EXPECT_LE(p.slices, needed);
            most = std::max(most, p.slices);
            history = p.nextHistory;
          }
          // At most: the history, initial, temporal and two spatial ping-pong slices.
          EXPECT_LE(most, 5u);
        }
      }
    }
  }
}

TEST(ReservoirSlices, DefaultsNeedTwoSlices) {
  // Temporal + one spatial iteration, no boiling filter, no debug AOV, no feedback.
  uint32_t history = Plan::kNone;
  for (int f = 0; f < 4; ++f) {
    const Plan p = planReservoirSlices(history, true, false, 1, false);
    EXPECT_EQ(p.slices, 2u) << "frame " << f;
    EXPECT_EQ(reservoirSlicesNeeded(true, false, 1, false), 2u);
    EXPECT_EQ(p.temporal, p.initial) << "temporal reuse writes over its own-pixel input";
    history = p.nextHistory;
  }
  // With the initial reservoirs kept (boiling filter or the shadowed AOV): three, also without
  // spatial reuse (the history, initial and temporal slices; DirectAov.TemporalCapBoundsReservoirM
  // lost frame 1's history when the buffer first grew from two to three).
  EXPECT_EQ(planReservoirSlices(1, true, true, 1, false).slices, 3u);
  EXPECT_EQ(planReservoirSlices(Plan::kNone, true, true, 0, false).slices, 2u);
  EXPECT_EQ(reservoirSlicesNeeded(true, true, 0, false), 3u);
  // Spatial reuse only: initial and one output.
  EXPECT_EQ(planReservoirSlices(Plan::kNone, false, false, 1, false).slices, 2u);
  EXPECT_EQ(planReservoirSlices(Plan::kNone, false, false, 0, false).slices, 1u);
}

}  // namespace
}  // namespace restir::passes
