// Rays traced per pass, counted on the GPU in the frames that ask for it (FrameConstants::countRays:
// `restir bench` after its measured frames) into the scene set's kSceneBindingRayCounters buffer,
// one uint per slot. Each ray-generation shader defines RAY_COUNTER_SLOT as its slot before its
// includes (glsl/ray_counter.glsl); the C++ side names the slots by the pass's timing scope
// (render/ray_counters.h), so a pass's rays per second are its count over its time.
#ifndef RESTIR_RAY_COUNTERS_H
#define RESTIR_RAY_COUNTERS_H
#include "shared_defs.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kRayCounterGBuffer = 0u;          // primary rays (scope gbuffer)
RT_CONST uint kRayCounterInitial = 1u;          // ReSTIR DI initial candidates' visibility (initial)
RT_CONST uint kRayCounterTemporal = 2u;         // unbiased temporal reuse's visibility (temporal)
RT_CONST uint kRayCounterSpatial = 3u;          // unbiased spatial reuse's visibility (spatial)
RT_CONST uint kRayCounterShade = 4u;            // the final shadow rays (shade)
RT_CONST uint kRayCounterIndirect = 5u;         // the path tracer's bounce and shadow rays (indirect)
RT_CONST uint kRayCounterReference = 6u;        // reference mode's paths (reference)
RT_CONST uint kRayCounterGiInitial = 7u;        // ReSTIR GI's initial paths (gi-initial)
RT_CONST uint kRayCounterGiTemporal = 8u;       // ReSTIR GI temporal reuse's visibility (gi-temporal)
RT_CONST uint kRayCounterGiSpatial = 9u;        // ReSTIR GI spatial reuse's visibility (gi-spatial)
RT_CONST uint kRayCounterGiShade = 10u;         // ReSTIR GI's final visibility (gi-shade)
RT_CONST uint kRayCounterTraceOnly = 11u;       // bare traces (--trace-only; scope trace-<kind>)
RT_CONST uint kRayCounterSlots = 12u;

RT_END_NAMESPACE
#endif
