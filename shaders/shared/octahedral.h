// Octahedral unit-vector encoding (Cigolle et al. 2014, "A Survey of Efficient Representations
// for Independent Unit Vectors", JCGT 3(2), Listing 1): n -> [-1, 1]^2 and back. The G-buffer
// stores its normals so, as two snorm16 (shared/gbuffer_pack.h).
#ifndef RESTIR_OCTAHEDRAL_H
#define RESTIR_OCTAHEDRAL_H
#include "shared/shared_defs.h"

RT_BEGIN_NAMESPACE

RT_FN vec2 octWrap(vec2 v) {
  return (vec2(1.0f) - abs(vec2(v.y, v.x))) * vec2(v.x >= 0.0f ? 1.0f : -1.0f, v.y >= 0.0f ? 1.0f : -1.0f);
}
// `n` must not be zero.
RT_FN vec2 octEncode(vec3 n) {
  n = n / (abs(n.x) + abs(n.y) + abs(n.z));
  vec2 p = vec2(n.x, n.y);
  return n.z >= 0.0f ? p : octWrap(p);
}
RT_FN vec3 octDecode(vec2 f) {
  vec3 n = vec3(f.x, f.y, 1.0f - abs(f.x) - abs(f.y));
  float t = max(-n.z, 0.0f);
  n.x += n.x >= 0.0f ? -t : t;
  n.y += n.y >= 0.0f ? -t : t;
  return normalize(n);
}

RT_END_NAMESPACE
#endif
