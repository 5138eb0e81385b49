// Bare-trace pass interface (trace_only_pass.cpp, trace_only.rgen): the rays of the scene the
// tracing passes trace, with no shading, so `restir bench --trace-limits` can set each pass's
// rays per second against what the hardware does with the same kind of ray.
#ifndef RESTIR_TRACE_ONLY_IO_H
#define RESTIR_TRACE_ONLY_IO_H
#include "shared/bindings.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kTraceOnlyBindingOutput = 0u;  // rgba32f: x 0 = no ray traced, 1 = the ray hit, 2 = it missed

RT_CONST uint kTracePrimary = 1u;  // camera rays through pixel centres, back faces culled (the G-buffer's rays)
RT_CONST uint kTraceShadow = 2u;   // from each G-buffer surface to a uniformly chosen point on a uniformly
                                   // chosen light, first hit ends it (the shadow rays of initial, reuse, shade, NEE)
RT_CONST uint kTraceRandom = 3u;   // from each G-buffer surface in a cosine-distributed direction, closest
                                   // hit (the bounce rays of the path tracers)

struct TraceOnlyConstants {
  uint mode;        // kTrace*
  uint lightCount;  // records in kSceneBindingLights (shadow mode)
  uint frameIndex;  // seeds the random numbers
  uint pad;
};

RT_END_NAMESPACE
#endif
