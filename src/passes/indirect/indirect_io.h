// Path-tracing interface shared by the indirect pass (indirect_pass.cpp, indirect.rgen), the
// reference pass (../reference/) and shaders/glsl/path_tracing.glsl: the indirect pass's
// bindings, the emitter lookup that maps a hit triangle to its light index, and the push constants.
#ifndef RESTIR_INDIRECT_IO_H
#define RESTIR_INDIRECT_IO_H
#include "shared/shared_defs.h"

RT_BEGIN_NAMESPACE

// Set kSetPass of the indirect pass (the lights and the emitter lookup are in the scene set,
// shared/bindings.h).
RT_CONST uint kIndirectBindingLighting = 0u;  // rgba32f: the frame's lighting image (read, += indirect)
RT_CONST uint kIndirectBindingIndirect = 1u;  // rgba32f: indirect radiance of this frame (AOV "indirect")
RT_CONST uint kIndirectBindingDirect = 2u;    // rgba32f: the direct-lighting AOV (+= BRDF-sampled 1-reflection paths)

// The emitter lookup (one uint buffer, three tables), built by buildEmitterLookup
// (indirect_pass.cpp) from Scene::emissiveTriangles and the light list, which holds the emissive
// triangles first, in that order, without the zero-area ones:
//   [0, tlasInstanceCount)  per TLAS instance (gl_InstanceID): index of its geometry table, or kNoEmitter
//   geometry table          per BLAS geometry of the instance's mesh (gl_GeometryIndexEXT): index
//                           of its triangle table, or kNoEmitter when the primitive does not emit
//   triangle table          per triangle (gl_PrimitiveID): the light index, or kNoEmitter
// A BRDF-sampled ray that hits an emitter finds the light's source pdf through it (for MIS).
RT_CONST uint kNoEmitter = 0xFFFFFFFFu;

// Miss shader indices (payload locations: shared/bindings.h): 0 = gbuffer.rmiss (bounce rays),
// 1 = shadow.rmiss.
RT_CONST uint kPathMissBounce = 0u;
RT_CONST uint kPathMissShadow = 1u;

// Push constants of both passes (<= 128 bytes).
struct PathTracingConstants {
  uint lightCount;        // records in kSceneBindingLights (0 = no next-event estimation)
  uint source;            // candidate source distribution: kSourceUniform / kSourcePower (restir_io.h)
  uint candidates;        // RIS candidates per next-event estimate (1 = plain light sampling)
  uint lobes;             // kLobe* of brdf.h
  uint maxBounces;        // longest path, in reflections (1 = direct lighting only; pbrt's maxDepth)
  uint rrStart;           // Russian roulette before continuing from the vertex of this reflection index on (>= 2)
  float clampMax;         // each contribution's largest channel is clamped to this; 0 = off
  uint frameIndex;        // seeds the random streams (indirect: frame; reference: first sample index)
  uint seed;              // the user's --seed (hashed into every stream)
  uint samples;           // reference: samples per pixel in this dispatch
  uint totalSamples;      // reference: samples in the running sum after this dispatch
  uint environmentLight;  // light index of the environment (kInvalidLight: none): BRDF rays that miss see it
  uint directMisSource;   // indirect: the direct pass's candidate source (kSource*) when it is combined with
                          // BRDF-sampled 1-reflection paths by MIS (DirectLightingConstants::bsdfMis); else kInvalidLight
  float directMisBoost;   // indirect: DirectLightingConstants::misLightBoost (the same weights on both sides)
  uint giOutputSlice;     // ReSTIR GI initial sampling (gi_initial.rgen): the reservoir slice it writes
};

RT_END_NAMESPACE
#endif
