// G-buffer pass interface shared by gbuffer_pass.cpp and the gbuffer shaders: the visibility
// record its closest-hit shader returns (the targets and their bindings are shared/bindings.h).
#ifndef RESTIR_GBUFFER_IO_H
#define RESTIR_GBUFFER_IO_H
#include "shared/bindings.h"

RT_BEGIN_NAMESPACE

// What the closest-hit shader hands back to the raygen shader (a visibility record).
struct PrimaryPayload {
  float hitT;         // < 0: miss
  uint instanceId;    // gl_InstanceID
  uint geometryIndex; // gl_GeometryIndexEXT
  uint primitiveId;   // gl_PrimitiveID
  vec2 barycentrics;  // (b1, b2); b0 = 1 - b1 - b2
  uint frontFacing;   // 1 when the ray hit the front face (glTF winding, determinant applied)
  uint pad;
};

RT_END_NAMESPACE
#endif
