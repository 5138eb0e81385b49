// Image error metrics (relMSE, RMSE, PSNR, what share the worst pixels hold) and the false-colour
// error heat map, used by `restir compare` and the image-quality tests.
#include "core/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "shared/math_constants.h"

namespace restir {
namespace {

void requireSameSize(const ImageF& test, const ImageF& reference) {
  if (test.width != reference.width || test.height != reference.height)
    throw Error("image sizes differ: " + std::to_string(test.width) + "x" +
                std::to_string(test.height) + " vs reference " + std::to_string(reference.width) +
                "x" + std::to_string(reference.height));
}

// Five stops of matplotlib's "inferno" (sRGB 0-255 at t = 0, 1/4, 1/2, 3/4, 1), interpolated
// in linear RGB so that luminance rises monotonically with t.
constexpr std::array<std::array<float, 3>, 5> kInfernoSrgb8 = {
    {{0, 0, 4}, {87, 16, 110}, {188, 55, 84}, {249, 142, 9}, {252, 255, 164}}};

// Heat-map scale: per-pixel relMSE from 1e-4 (ramp start, black) to 1 (ramp end, pale yellow),
// one quarter of the ramp per decade; values outside are clamped.
constexpr double kHeatmapLog10Min = -4.0;
constexpr double kHeatmapLog10Max = 0.0;

std::array<float, 3> inferno(float t) {
  const float x = std::clamp(t, 0.0f, 1.0f) * float(kInfernoSrgb8.size() - 1);
  const size_t i = std::min(size_t(x), kInfernoSrgb8.size() - 2);
  const float f = x - float(i);
  std::array<float, 3> rgb;
  for (int c = 0; c < 3; ++c) {
    const float a = srgbToLinear(kInfernoSrgb8[i][c] / 255.0f);
    const float b = srgbToLinear(kInfernoSrgb8[i + 1][c] / 255.0f);
    rgb[c] = a + (b - a) * f;
  }
  return rgb;
}

}  // namespace

ImageF luminanceImage(const ImageF& image) {
  ImageF out = image;
  for (size_t i = 0; i + 3 < out.rgba.size(); i += 4) {
    const float y = shared::luminance(glm::vec3(out.rgba[i], out.rgba[i + 1], out.rgba[i + 2]));
    out.rgba[i] = out.rgba[i + 1] = out.rgba[i + 2] = y;
  }
  return out;
}

double pixelRelativeError(const float* a, const float* b, double epsilon) {
  double rel = 0.0;
  for (size_t c = 0; c < 3; ++c) {
    const double d = double(a[c]) - double(b[c]);
    rel += d * d / (double(b[c]) * b[c] + epsilon);
  }
  return rel / 3.0;
}

ImageError compareImages(const ImageF& test, const ImageF& reference, double epsilon) {
  requireSameSize(test, reference);
  const size_t pixelCount = size_t(test.width) * test.height;
  ImageError result;
  if (pixelCount == 0) return result;
  // Per-pixel relative squared error e_i (mean over RGB); non-finite values sort as the largest.
  std::vector<double> pixelRel(pixelCount);
  double relSum = 0.0, sqSum = 0.0, sumA = 0.0, sumB = 0.0;
  double worst = -1.0;
  size_t worstIndex = 0;
  for (size_t i = 0; i < pixelCount; ++i) {
    for (size_t c = 0; c < 3; ++c) {
      const double a = test.rgba[i * 4 + c];
      const double b = reference.rgba[i * 4 + c];
      sqSum += (a - b) * (a - b);
      sumA += a;
      sumB += b;
    }
    const double rel = pixelRelativeError(&test.rgba[i * 4], &reference.rgba[i * 4], epsilon);
    relSum += rel;
    const double e = std::isnan(rel) ? std::numeric_limits<double>::infinity() : rel;
    pixelRel[i] = e;
    if (e > worst) {
      worst = e;
      worstIndex = i;
    }
  }
  const double n = double(pixelCount) * 3.0;
  const double mse = sqSum / n;
  result.relMse = relSum / double(pixelCount);
  result.rmse = std::sqrt(mse);
  result.psnr = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  result.meanA = sumA / n;
  result.meanB = sumB / n;

  result.pixelRelMseMax = std::isnan(relSum) ? std::numeric_limits<double>::quiet_NaN() : worst;
  result.worstX = uint32_t(worstIndex % test.width);
  result.worstY = uint32_t(worstIndex / test.width);
  for (size_t c = 0; c < 3; ++c) {
    result.worstTest += test.rgba[worstIndex * 4 + c] / 3.0;
    result.worstReference += reference.rgba[worstIndex * 4 + c] / 3.0;
  }
  // Descending order; the worst 1 % are the first ceil(N / 100).
  std::sort(pixelRel.begin(), pixelRel.end(), std::greater<double>());
  const size_t worstCount = (pixelCount + 99) / 100;
  double worstSum = 0.0;
  for (size_t i = 0; i < worstCount; ++i) worstSum += pixelRel[i];
  const double total = relSum;
  result.worstPercentShare = total > 0.0 ? std::min(1.0, worstSum / total) : 0.0;
  if (!std::isfinite(total)) result.worstPercentShare = std::numeric_limits<double>::quiet_NaN();
  // percentile() of core/stats.h on the ascending order: rank 0.99 (N - 1) from the bottom.
  const double rank = 0.99 * double(pixelCount - 1);
  const size_t below = size_t(rank);
  const size_t above = std::min(below + 1, pixelCount - 1);
  const double lo = pixelRel[pixelCount - 1 - below], hi = pixelRel[pixelCount - 1 - above];
  const double f = rank - double(below);
  // lo <= hi; an infinite rank value is taken as it is (inf - inf would be NaN).
  result.pixelRelMseP99 = std::isinf(hi) ? (f > 0.0 ? hi : lo) : lo + (hi - lo) * f;
  return result;
}

ImageF errorHeatmap(const ImageF& test, const ImageF& reference, double epsilon) {
  requireSameSize(test, reference);
  ImageF heatmap(test.width, test.height);
  for (uint32_t y = 0; y < test.height; ++y) {
    for (uint32_t x = 0; x < test.width; ++x) {
      const double rel = pixelRelativeError(test.at(x, y), reference.at(x, y), epsilon);
      // log10(0) = -inf clamps to the bottom of the ramp.
      const double t = (std::log10(rel) - kHeatmapLog10Min) / (kHeatmapLog10Max - kHeatmapLog10Min);
      const std::array<float, 3> rgb = inferno(std::isnan(t) ? 1.0f : float(t));
      float* out = heatmap.at(x, y);
      out[0] = rgb[0];
      out[1] = rgb[1];
      out[2] = rgb[2];
      out[3] = 1.0f;
    }
  }
  return heatmap;
}

}  // namespace restir
