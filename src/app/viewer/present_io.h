// The viewer's present pass (present.comp): push constants and bindings, shared by the C++ side
// (presenter.cpp) and the shader.
#ifndef RESTIR_VIEWER_PRESENT_IO_H
#define RESTIR_VIEWER_PRESENT_IO_H

#include "shared/shared_defs.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kPresentGroupSize = 8;      // workgroup is kPresentGroupSize^2 pixels
RT_CONST uint kPresentBindingSource = 0;  // rgba16f storage image: linear values to display
RT_CONST uint kPresentBindingTarget = 1;  // rgba8 storage image: display-encoded, then blitted

struct PresentConstants {
  float exposureScale;  // 2^exposure (stops), applied to every channel before the tone map
  uint aces;            // 1: ACES filmic fit (beauty images); 0: clamp to [0,1] (data AOVs)
  uint srgb;            // 1: sRGB-encode after the tone map; 0: write the clamped values
  uint pad;
};

RT_END_NAMESPACE

#endif  // RESTIR_VIEWER_PRESENT_IO_H
