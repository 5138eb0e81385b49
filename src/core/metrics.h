// Image error metrics for `restir compare` and the quality tests. RGB channels only.
#pragma once

#include "core/image.h"

namespace restir {

struct ImageError {
  double relMse = 0.0;  // mean over pixels and RGB of (a - b)^2 / (b^2 + epsilon), b = reference
  double rmse = 0.0;    // sqrt(mean (a - b)^2)
  double psnr = 0.0;    // 10 log10(1 / MSE) with peak 1 (dB); +inf when identical
  double meanA = 0.0;   // mean RGB value of the test image
  double meanB = 0.0;   // mean RGB value of the reference

  // What the error is made of. e_i is pixel i's relative squared error, the mean over RGB of
  // (a - b)^2 / (b^2 + epsilon), so relMse is the mean of e_i over the pixels.
  double worstPercentShare = 0.0;  // share of sum(e_i) held by the ceil(N / 100) pixels of
                                   // largest e_i, in [0, 1] (0.01 when every pixel errs alike,
                                   // near 1 when a few fireflies hold the error); 0 if no error
  double pixelRelMseP99 = 0.0;     // 99th percentile of e_i (core/stats.h percentile: linear
                                   // interpolation between closest ranks)
  double pixelRelMseMax = 0.0;     // the worst pixel's e_i
  uint32_t worstX = 0, worstY = 0;  // where it is (x right, y down; the first one in row order)
  double worstTest = 0.0;           // mean RGB of the test image at the worst pixel
  double worstReference = 0.0;      // mean RGB of the reference at the worst pixel
};

constexpr double kRelMseEpsilon = 0.01;

// Pixel i's relative squared error e_i: the mean over RGB of (a - b)^2 / (b^2 + epsilon), for
// the RGBA pixels a (test) and b (reference). NaN when a channel of a is NaN.
double pixelRelativeError(const float* a, const float* b, double epsilon = kRelMseEpsilon);

// Throws restir::Error if the sizes differ. A non-finite e_i (NaN or infinity in the test image)
// counts as the largest error in the worst-pixel statistics.
ImageError compareImages(const ImageF& test, const ImageF& reference,
                         double epsilon = kRelMseEpsilon);

// The image with each pixel's RGB replaced by its Rec. 709 luminance (shared/math_constants.h's
// luminance()), alpha kept: compareImages on two such images measures the error of brightness
// alone, without the colour noise a one-sample estimator keeps however well it resamples.
ImageF luminanceImage(const ImageF& image);

// Per-pixel relative squared error (mean over RGB), mapped to a false-colour heat map (for
// --heatmap): an approximation of matplotlib's "inferno" ramp, log-scaled from relMSE 1e-4
// (black) to 1 (pale yellow), one quarter of the ramp per decade, clamped outside; NaN shows as
// the top. The result is linear RGB with A = 1: write it with ToneMap::None to see the ramp.
ImageF errorHeatmap(const ImageF& test, const ImageF& reference, double epsilon = kRelMseEpsilon);

}  // namespace restir
