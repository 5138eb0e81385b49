// A converged estimate from B independent batches: per pixel and RGB channel, the mean and the
// variance of that mean from the batches' spread; and the relMSE two such independent unbiased
// estimates are expected to have against each other. Used by the convergence tests of the
// indirect pass and of ReSTIR GI.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/image.h"
#include "core/metrics.h"

namespace restir::test {

struct Converged {
  ImageF mean;
  std::vector<double> varianceOfMean;  // per pixel and RGB channel
};

// Per pixel and channel: mean and variance of the mean over B >= 2 independent estimates.
inline Converged fromBatches(const std::vector<ImageF>& batches) {
  const uint32_t w = batches[0].width, h = batches[0].height;
  Converged c;
  c.mean = ImageF(w, h);
  c.varianceOfMean.assign(size_t(w) * h * 3, 0.0);
  const double B = double(batches.size());
  for (size_t p = 0; p < size_t(w) * h; ++p) {
    for (size_t ch = 0; ch < 3; ++ch) {
      double s = 0.0, s2 = 0.0;
      for (const ImageF& b : batches) {
        const double v = b.rgba[p * 4 + ch];
        s += v;
        s2 += v * v;
      }
      const double m = s / B;
      c.mean.rgba[p * 4 + ch] = float(m);
      c.varianceOfMean[p * 3 + ch] = std::max(0.0, (s2 - B * m * m) / (B - 1)) / B;
    }
    c.mean.rgba[p * 4 + 3] = 1.0f;
  }
  return c;
}

// E[relMSE] of two independent unbiased estimates of one image (b's mean in the denominator,
// as compareImages).
inline double expectedRelMse(const Converged& a, const Converged& b) {
  double sum = 0.0;
  for (size_t p = 0; p < size_t(b.mean.width) * b.mean.height; ++p)
    for (size_t ch = 0; ch < 3; ++ch) {
      const double ref = b.mean.rgba[p * 4 + ch];
      sum += (a.varianceOfMean[p * 3 + ch] + b.varianceOfMean[p * 3 + ch]) / (ref * ref + kRelMseEpsilon);
    }
  return sum / (double(b.mean.width) * b.mean.height * 3);
}

}  // namespace restir::test
