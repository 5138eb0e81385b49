#version 460
// The viewer's present pass: the renderer's linear rgba16f output to display-encoded rgba8,
// with exactly the encoding of core/image.cpp's PNG writer, quantised like it (round to nearest).
#include "shared/shared_defs.h"
#include "shared/tonemap.h"
#include "app/viewer/present_io.h"

layout(local_size_x = kPresentGroupSize, local_size_y = kPresentGroupSize) in;
layout(set = 0, binding = kPresentBindingSource, rgba16f) uniform readonly image2D uSource;
layout(set = 0, binding = kPresentBindingTarget, rgba8) uniform writeonly image2D uTarget;
layout(push_constant, scalar) uniform PushBlock { PresentConstants pc; };

float quantize(float v) { return floor(v * 255.0f + 0.5f) / 255.0f; }

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uTarget);
  if (pixel.x >= size.x || pixel.y >= size.y) return;
  vec4 linear = imageLoad(uSource, pixel);
  vec3 encoded;
  encoded.x = quantize(tonemapEncode(linear.x, pc.exposureScale, pc.aces, pc.srgb));
  encoded.y = quantize(tonemapEncode(linear.y, pc.exposureScale, pc.aces, pc.srgb));
  encoded.z = quantize(tonemapEncode(linear.z, pc.exposureScale, pc.aces, pc.srgb));
  imageStore(uTarget, pixel, vec4(encoded, 1.0f));
}
