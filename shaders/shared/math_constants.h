// Constants and small helpers shared by every shared header.
#ifndef RESTIR_MATH_CONSTANTS_H
#define RESTIR_MATH_CONSTANTS_H
#include "shared_defs.h"

RT_BEGIN_NAMESPACE

RT_CONST float kPi = 3.14159265358979323846f;
RT_CONST float kInvPi = 0.31830988618379067154f;
RT_CONST float kTwoPi = 6.28318530717958647692f;

// The largest finite half float: what values stored in fp16 are clamped to, so that a firefly
// or an HDR sun cannot become an infinity.
RT_CONST float kHalfMax = 65504.0f;

// Rec. 709 luminance of linear RGB.
RT_FN float luminance(vec3 rgb) { return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z; }

RT_FN float saturate(float x) { return clamp(x, 0.0f, 1.0f); }

// True when x is neither NaN nor +-Inf.
RT_FN bool isFiniteFloat(float x) { return !(isnan(x) || isinf(x)); }

RT_END_NAMESPACE
#endif
