// Tests of core/metrics: relMSE, RMSE and PSNR against hand-computed values, and the heat map.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/metrics.h"

namespace {

restir::ImageF constantImage(uint32_t w, uint32_t h, float r, float g, float b) {
  restir::ImageF image(w, h);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      float* p = image.at(x, y);
      p[0] = r, p[1] = g, p[2] = b, p[3] = 1.0f;
    }
  return image;
}

double luminance(const float* rgb) { return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]; }

}  // namespace

TEST(CoreMetrics, IdenticalImagesHaveZeroErrorAndInfinitePsnr) {
  const restir::ImageF image = constantImage(8, 4, 0.3f, 0.6f, 0.9f);
  const restir::ImageError e = restir::compareImages(image, image);
  EXPECT_EQ(e.relMse, 0.0);
  EXPECT_EQ(e.rmse, 0.0);
  EXPECT_EQ(e.psnr, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(e.meanA, 0.6, 1e-7);
  EXPECT_NEAR(e.meanB, 0.6, 1e-7);
}

TEST(CoreMetrics, ConstantOffsetGivesAnalyticValues) {
  // Reference (0.5, 0.25, 0) everywhere, test = reference + 0.1 on every channel.
  //   (a-b)^2 = 0.01 per channel, MSE = 0.01, RMSE = 0.1, PSNR = 10 log10(100) = 20 dB.
  //   relMSE = (0.01/(0.25+0.01) + 0.01/(0.0625+0.01) + 0.01/(0+0.01)) / 3
  //          = (1/26 + 1/7.25 + 1) / 3.
  // Values are floats, so 0.1 offsets carry float rounding: compare to 1e-6 relative.
  const restir::ImageF reference = constantImage(5, 3, 0.5f, 0.25f, 0.0f);
  const restir::ImageF test = constantImage(5, 3, 0.6f, 0.35f, 0.1f);
  const restir::ImageError e = restir::compareImages(test, reference);
  const double expectedRel = (1.0 / 26.0 + 1.0 / 7.25 + 1.0) / 3.0;
  EXPECT_NEAR(e.relMse, expectedRel, 1e-6 * expectedRel);
  EXPECT_NEAR(e.rmse, 0.1, 1e-6);
  EXPECT_NEAR(e.psnr, 20.0, 1e-4);
  EXPECT_NEAR(e.meanA, (0.6 + 0.35 + 0.1) / 3.0, 1e-6);
  EXPECT_NEAR(e.meanB, 0.25, 1e-7);
}

TEST(CoreMetrics, RelMseUsesReferenceInDenominatorAndGivenEpsilon) {
  // a = 0, b = 1: (1)^2 / (1 + eps); swapped, a = 1, b = 0: 1 / eps.
  const restir::ImageF zero = constantImage(2, 2, 0.0f, 0.0f, 0.0f);
  const restir::ImageF one = constantImage(2, 2, 1.0f, 1.0f, 1.0f);
  EXPECT_NEAR(restir::compareImages(zero, one, 0.5).relMse, 1.0 / 1.5, 1e-12);
  EXPECT_NEAR(restir::compareImages(one, zero, 0.5).relMse, 2.0, 1e-12);
  EXPECT_NEAR(restir::compareImages(one, zero).relMse, 100.0, 1e-9);
}

TEST(CoreMetrics, AlphaIsIgnored) {
  restir::ImageF a = constantImage(2, 2, 0.2f, 0.2f, 0.2f);
  const restir::ImageF b = a;
  for (size_t i = 3; i < a.rgba.size(); i += 4) a.rgba[i] = 0.0f;
  EXPECT_EQ(restir::compareImages(a, b).rmse, 0.0);
}

TEST(CoreMetrics, SizeMismatchThrows) {
  const restir::ImageF a(4, 4), b(4, 5);
  EXPECT_THROW(restir::compareImages(a, b), restir::Error);
  EXPECT_THROW(restir::errorHeatmap(a, b), restir::Error);
}

TEST(CoreMetrics, HeatmapHasImageSizeAndIsBrighterWhereErrorIsLarger) {
  const restir::ImageF reference = constantImage(4, 1, 0.5f, 0.5f, 0.5f);
  restir::ImageF test = reference;
  // Offsets giving per-pixel relMSE 0, ~3.8e-4, ~3.8e-2, ~3.8 (0.26 = b^2 + eps).
  const float offsets[4] = {0.0f, 0.01f, 0.1f, 1.0f};
  for (uint32_t x = 0; x < 4; ++x)
    for (int c = 0; c < 3; ++c) test.at(x, 0)[c] += offsets[x];
  const restir::ImageF heatmap = restir::errorHeatmap(test, reference);
  ASSERT_EQ(heatmap.width, 4u);
  ASSERT_EQ(heatmap.height, 1u);
  for (uint32_t x = 1; x < 4; ++x)
    EXPECT_GT(luminance(heatmap.at(x, 0)), luminance(heatmap.at(x - 1, 0))) << x;
  EXPECT_LT(luminance(heatmap.at(0, 0)), 1e-3);  // zero error: the black end
  EXPECT_GT(luminance(heatmap.at(3, 0)), 0.9);   // above the top of the scale: pale yellow
  for (uint32_t x = 0; x < 4; ++x) EXPECT_EQ(heatmap.at(x, 0)[3], 1.0f);
}

TEST(CoreMetrics, HeatmapLuminanceRisesSteadilyAcrossTheScale) {
  // 61 pixels with relMSE 10^(-5 ... +1): luminance never decreases along the log scale.
  const uint32_t n = 61;
  restir::ImageF reference(n, 1), test(n, 1);
  for (uint32_t x = 0; x < n; ++x) {
    const double rel = std::pow(10.0, -5.0 + 6.0 * x / (n - 1));
    for (int c = 0; c < 3; ++c) {
      reference.at(x, 0)[c] = 0.0f;
      test.at(x, 0)[c] = float(std::sqrt(rel * restir::kRelMseEpsilon));
    }
  }
  const restir::ImageF heatmap = restir::errorHeatmap(test, reference);
  for (uint32_t x = 1; x < n; ++x)
    EXPECT_GE(luminance(heatmap.at(x, 0)), luminance(heatmap.at(x - 1, 0))) << x;
}

// Worst-pixel statistics. Each pixel below has reference 0 and test value sqrt(e / 100) on all
// three channels, so its relative squared error is exactly e (a^2 / (0 + 0.01)) up to float
// rounding of the value.
namespace {

restir::ImageF imageWithPixelErrors(const std::vector<double>& errors, uint32_t width, restir::ImageF& reference) {
  const uint32_t height = uint32_t(errors.size() / width);
  restir::ImageF test(width, height);
  reference = restir::ImageF(width, height);
  for (size_t i = 0; i < errors.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      test.rgba[i * 4 + c] = float(std::sqrt(errors[i] * restir::kRelMseEpsilon));
      reference.rgba[i * 4 + c] = 0.0f;
    }
  }
  return test;
}

}  // namespace

TEST(CoreMetrics, PixelRelativeErrorIsTheMeanOverRgb) {
  // (a - b)^2 / (b^2 + epsilon) per channel: 1 / 1.01, 0, 0.25 / 0.01; alpha is ignored.
  const float a[4] = {2.0f, 1.0f, 0.5f, 7.0f}, b[4] = {1.0f, 1.0f, 0.0f, 0.0f};
  EXPECT_NEAR(restir::pixelRelativeError(a, b), (1.0 / 1.01 + 25.0) / 3.0, 1e-12);
  const float nan[4] = {std::nanf(""), 0.0f, 0.0f, 1.0f};
  EXPECT_TRUE(std::isnan(restir::pixelRelativeError(nan, b)));
}

TEST(CoreMetrics, WorstStatisticsOfIdenticalImagesAreZero) {
  const restir::ImageF image = constantImage(10, 10, 0.3f, 0.6f, 0.9f);
  const restir::ImageError e = restir::compareImages(image, image);
  EXPECT_EQ(e.worstPercentShare, 0.0);
  EXPECT_EQ(e.pixelRelMseP99, 0.0);
  EXPECT_EQ(e.pixelRelMseMax, 0.0);
}

TEST(CoreMetrics, UniformErrorGivesTheWorstPercentOnePercent) {
  // 20 x 10 pixels, all with the same error: the worst ceil(200 / 100) = 2 pixels hold 2 / 200 of
  // it, and the 99th percentile and the maximum both equal the per-pixel error, here the relMSE.
  const restir::ImageF reference = constantImage(20, 10, 0.5f, 0.25f, 0.0f);
  const restir::ImageF test = constantImage(20, 10, 0.6f, 0.35f, 0.1f);
  const restir::ImageError e = restir::compareImages(test, reference);
  EXPECT_NEAR(e.worstPercentShare, 0.01, 1e-12);
  EXPECT_NEAR(e.pixelRelMseP99, e.relMse, 1e-12);
  EXPECT_NEAR(e.pixelRelMseMax, e.relMse, 1e-12);
}

TEST(CoreMetrics, TwoFirefliesInTwoHundredPixelsHoldAllTheError) {
  // 198 exact pixels and two with e = 4 and e = 9 at (3, 1) and (17, 8) of a 20 x 10 image.
  std::vector<double> errors(200, 0.0);
  errors[1 * 20 + 3] = 4.0;
  errors[8 * 20 + 17] = 9.0;
  restir::ImageF reference;
  const restir::ImageF test = imageWithPixelErrors(errors, 20, reference);
  const restir::ImageError e = restir::compareImages(test, reference);
  EXPECT_NEAR(e.relMse, 13.0 / 200.0, 1e-6);
  EXPECT_NEAR(e.worstPercentShare, 1.0, 1e-12);
  EXPECT_NEAR(e.pixelRelMseMax, 9.0, 1e-5);
  EXPECT_EQ(e.worstX, 17u);
  EXPECT_EQ(e.worstY, 8u);
  EXPECT_NEAR(e.worstTest, std::sqrt(0.09), 1e-6);
  EXPECT_EQ(e.worstReference, 0.0);
  // Ascending order: 198 zeros, 4, 9. Rank 0.99 x 199 = 197.01 lies between the last zero
  // (rank 197) and 4 (rank 198): 0.01 x 4.
  EXPECT_NEAR(e.pixelRelMseP99, 0.04, 1e-6);
}

TEST(CoreMetrics, RampOfErrorsGivesAnalyticShareAndPercentile) {
  // e_i = i for i = 0 .. 999 (a 100 x 10 image, shuffled so order in the image does not matter):
  // total 999 x 1000 / 2 = 499500; the worst 10 are 990 .. 999, summing to 9945; the 99th
  // percentile's rank is 0.99 x 999 = 989.01, so it is 989.01; the maximum 999 sits where i = 999 went.
  std::vector<double> errors(1000);
  for (size_t i = 0; i < errors.size(); ++i) errors[(i * 617) % 1000] = double(i);  // 617 coprime with 1000
  restir::ImageF reference;
  const restir::ImageF test = imageWithPixelErrors(errors, 100, reference);
  const restir::ImageError e = restir::compareImages(test, reference);
  EXPECT_NEAR(e.relMse, 499.5, 499.5 * 1e-6);
  EXPECT_NEAR(e.worstPercentShare, 9945.0 / 499500.0, 1e-6);
  EXPECT_NEAR(e.pixelRelMseP99, 989.01, 989.01 * 1e-6);
  EXPECT_NEAR(e.pixelRelMseMax, 999.0, 999.0 * 1e-6);
  const size_t worstIndex = (999 * 617) % 1000;
  EXPECT_EQ(e.worstX, worstIndex % 100);
  EXPECT_EQ(e.worstY, worstIndex / 100);
}

TEST(CoreMetrics, WorstPercentRoundsThePixelCountUp) {
  // 150 pixels: the worst ceil(1.5) = 2 pixels. Errors 1 (148 pixels), 2 and 3: share (3 + 2) / 153.
  std::vector<double> errors(150, 1.0);
  errors[10] = 2.0;
  errors[100] = 3.0;
  restir::ImageF reference;
  const restir::ImageF test = imageWithPixelErrors(errors, 15, reference);
  EXPECT_NEAR(restir::compareImages(test, reference).worstPercentShare, 5.0 / 153.0, 1e-6);
}

TEST(CoreMetrics, NanPixelIsTheWorstAndPoisonsTheTotals) {
  restir::ImageF reference = constantImage(10, 10, 0.5f, 0.5f, 0.5f);
  restir::ImageF test = reference;
  test.at(4, 7)[1] = std::numeric_limits<float>::quiet_NaN();
  test.at(1, 1)[0] = 2.0f;
  const restir::ImageError e = restir::compareImages(test, reference);
  EXPECT_TRUE(std::isnan(e.relMse));
  EXPECT_TRUE(std::isnan(e.worstPercentShare));
  EXPECT_EQ(e.worstX, 4u);
  EXPECT_EQ(e.worstY, 7u);
}

TEST(CoreMetrics, LuminanceCompareDropsColourErrorButKeepsBrightnessError) {
  // A red-for-grey swap of equal luminance is a large RGB error and none in luminance; a 10 %
  // brighter test image is the same 1 % relative error (b^2 >> epsilon) either way.
  const float y = 0.2126f * 2.0f;  // luminance of (2, 0, 0)
  const restir::ImageF grey = constantImage(8, 8, y, y, y);
  const restir::ImageF red = constantImage(8, 8, 2.0f, 0.0f, 0.0f);
  EXPECT_GT(restir::compareImages(red, grey).relMse, 1.0);
  EXPECT_NEAR(restir::compareImages(restir::luminanceImage(red), restir::luminanceImage(grey)).relMse, 0.0, 1e-12);
  const restir::ImageF brighter = constantImage(8, 8, 1.1f * y, 1.1f * y, 1.1f * y);
  const double e = restir::compareImages(restir::luminanceImage(brighter), restir::luminanceImage(grey), 0.0).relMse;
  EXPECT_NEAR(e, 0.01, 1e-5);
  // Alpha is kept, colour goes: every channel holds the luminance.
  const restir::ImageF l = restir::luminanceImage(red);
  EXPECT_FLOAT_EQ(l.at(3, 3)[0], y);
  EXPECT_FLOAT_EQ(l.at(3, 3)[2], y);
  EXPECT_FLOAT_EQ(l.at(3, 3)[3], red.at(3, 3)[3]);
}
