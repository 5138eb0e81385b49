// Composite pass interface (composite_pass.cpp and composite.comp): final colour = emission of
// the primary hit + lighting (direct + indirect, denoised or not), then accumulation.
#ifndef RESTIR_COMPOSITE_IO_H
#define RESTIR_COMPOSITE_IO_H
#include "shared/shared_defs.h"

RT_BEGIN_NAMESPACE

// Set kSetPass (the G-buffer sets: shared/bindings.h):
RT_CONST uint kCompositeBindingLighting = 0u;  // rgba16f: reflected radiance of this frame (no emission): lighting or a denoiser output
RT_CONST uint kCompositeBindingAccum = 1u;     // rgba32f: this frame's accumulation (rgb mean, a frames; made when --accumulate first runs)
RT_CONST uint kCompositeBindingHistory = 2u;   // rgba32f: last frame's accumulation (ping-pong partner)

RT_CONST uint kCompositeGroupSize = 8u;

RT_CONST uint kAccumulateOff = 0u;
RT_CONST uint kAccumulateMean = 1u;         // running mean of a still view, same pixel
RT_CONST uint kAccumulateReprojected = 2u;  // exponential moving average through the motion vectors

struct CompositeConstants {
  uint accumulateMode;        // kAccumulate*
  uint accumulatedFrames;     // mean: frames already in the history (0 = reset)
  uint historyValid;          // reprojected: last frame's accumulation and G-buffer are usable
  float maxHistory;           // reprojected: frames the history length is capped at, 1 / (1 - weight)
  float depthTolerance;       // reprojected: relative depth difference that rejects a history tap
  float normalCosTolerance;   // reprojected: cosine of the normal difference that rejects a tap
  uint pad0;
  uint pad1;
};

RT_END_NAMESPACE
#endif
