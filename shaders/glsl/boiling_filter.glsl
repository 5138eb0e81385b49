// GLSL-only: the boiling filter's group test (shared/resampling.h, boilingFilterMultiplier),
// shared by direct lighting's and ReSTIR GI's filter passes. The compute shader that includes it
// runs kBoilingFilterGroupSize x kBoilingFilterGroupSize invocations a group; each passes its
// reservoir's weight pHat(Y) W (0 for an empty reservoir or a pixel outside the image), the group
// averages the non-zero ones in shared memory, and the test says whether this weight is more than
// boilingFilterMultiplier(strength) times that mean. Every invocation of the group must call it
// (it holds barriers).
#ifndef RESTIR_BOILING_FILTER_GLSL
#define RESTIR_BOILING_FILTER_GLSL
#include "shared/resampling.h"

const uint kBoilingGroupThreads = kBoilingFilterGroupSize * kBoilingFilterGroupSize;
shared float sBoilingWeight[kBoilingGroupThreads];
shared uint sBoilingCount[kBoilingGroupThreads];

float boilingGroupMean(float weight) {
  uint t = gl_LocalInvocationIndex;
  sBoilingWeight[t] = weight;
  sBoilingCount[t] = weight > 0.0 ? 1u : 0u;
  barrier();
  for (uint stride = kBoilingGroupThreads / 2u; stride > 0u; stride >>= 1u) {
    if (t < stride) {
      sBoilingWeight[t] += sBoilingWeight[t + stride];
      sBoilingCount[t] += sBoilingCount[t + stride];
    }
    barrier();
  }
  return sBoilingCount[0] > 0u ? sBoilingWeight[0] / float(sBoilingCount[0]) : 0.0;
}

bool boilingFilterRejects(float weight, float strength) {
  return weight > boilingGroupMean(weight) * boilingFilterMultiplier(strength);
}

#endif
