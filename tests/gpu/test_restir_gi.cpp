// ReSTIR GI (src/passes/restir_gi): accumulated, it converges to the path tracer's indirect
// lighting (unbiased within 1 %, biased within 3 %, plus the noise of both) on CornellBox
// (--lambert) and builtin:bleed, and leaves the direct lighting's BRDF half exactly as the path
// tracer does; its reservoirs' confidence grows as temporal reuse says; an orbiting camera gives
// no NaN and no runaway weights; the --indirect choices on the command line. Tolerances come from
// the spread of independent batches.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "common/run_command.h"
#include "common/test_paths.h"
#include "common/test_stats.h"
#include "core/metrics.h"
#include "common/converged_image.h"
#include "gpu_test_util.h"
#include "scene/camera_path.h"
#include "scene/loader.h"
#include "shared/denoise.h"
#include "shared/resampling.h"

namespace restir::test {
namespace {

using render::Aov;



// What B independent batches of L frames of one indirect mode give: per batch the mean over its
// frames of the indirect and direct AOVs.
struct Batches {
  std::vector<ImageF> indirect;
  std::vector<double> indirectMeans, directMeans;
};

Batches runBatches(const scene::Scene& s, const scene::Camera& cam, render::RendererSettings rs, uint32_t B,
                   uint32_t L) {
  // One renderer; each batch has its own --seed and starts without history (resetHistory), so
  // the batches are independent.
  Batches out;
  render::Renderer r(gpuContext(), s, rs);
  for (uint32_t b = 0; b < B; ++b) {
    rs.seed = 100 + b;
    r.applySettings(rs);
    r.resetHistory();
    ImageF sum(rs.width, rs.height);
    double direct = 0.0;
    for (uint32_t f = 0; f < L; ++f) {
      render::FrameInput in;
      in.camera = in.prevCamera = cam;
      in.frameIndex = 1000 * b + f;  // the direct pass's streams follow the frame index, not --seed
      r.render(in);
      const ImageF ind = r.readback(Aov::Indirect);
      for (size_t i = 0; i < sum.rgba.size(); ++i) sum.rgba[i] += ind.rgba[i] / float(L);
      direct += imageMean(r.readback(Aov::Direct)) / double(L);
    }
    EXPECT_TRUE(allFinite(sum));
    out.indirectMeans.push_back(imageMean(sum));
    out.directMeans.push_back(direct);
    out.indirect.push_back(std::move(sum));
  }
  return out;
}

struct GiCase {
  const char* scene;
  passes::BiasMode bias;
};

std::string caseName(const GiCase& c) {
  return fmt::format("{}_{}", c.scene, c.bias == passes::BiasMode::Unbiased ? "Unbiased" : "Biased");
}

class RestirGiConvergence : public GpuTest, public ::testing::WithParamInterface<GiCase> {};

// Spatiotemporal ReSTIR GI (jittered, 3 reflections, diffuse lobe only) accumulated over B
// independent batches of L frames, against the path tracer (--indirect path) with the same
// batches: the indirect AOV's image mean within 1 % (unbiased) or 3 % (biased) plus 3 standard
// errors of the paired difference, that standard error below 0.5 %. Unbiased also per pixel:
// relMSE below 3x what the two estimates' variances predict (an upper bound: they are positively
// correlated). And the direct AOV (light samples plus the first BRDF ray's MIS-weighted
// emission) agrees between the two modes within 4 standard errors plus 0.1 %: GI closes the paths
// of one reflection exactly as the path tracer does.
TEST_P(RestirGiConvergence, IndirectConvergesToThePathTracer) {
  const GiCase c = GetParam();
  const bool cornell = std::string(c.scene) == "CornellBox";
  scene::Scene s;
  if (cornell) {
    RESTIR_REQUIRE_SHARED_SCENES(dir);
    s = scene::loadScene((dir / "CornellBox/glTF/cornellBox.gltf").string());
  } else {
    s = scene::loadScene("builtin:bleed");
  }
  const scene::Camera cam = s.cameras.at(0);
  const uint32_t B = 32, L = 32;
  render::RendererSettings rs;
  rs.width = 48;
  rs.height = 36;
  rs.jitter = true;
  rs.direct.mode = passes::DirectMode::Power;  // the direct part is not under test: cheap and independent per frame
  rs.direct.lambertOnly = true;
  rs.indirect.bounces = 3;
  rs.restirGi.bias = c.bias;
  rs.restirGi.spatialRadius = 3.0f;  // 6 % of the width (the default 30 px is 1.6 % of 1920)
  // A short history: reuse spreads CornellBox's rare bright paths (x_s on the ceiling above the
  // light) over many pixels and frames, and the batch means' spread with the default cap of 20
  // left a standard error of 1.4 % (cap 4: 0.5 % at 24 batches). Unbiasedness does not depend on the cap.
  rs.restirGi.temporalCap = 4.0f;

  rs.indirect.mode = passes::IndirectMode::RestirGi;
  const Batches gi = runBatches(s, cam, rs, B, L);
  rs.indirect.mode = passes::IndirectMode::Path;
  const Batches path = runBatches(s, cam, rs, B, L);

  // Batch b of both modes has the same --seed and frame indices, and GI's initial samples are the
  // path tracer's paths (the same random stream), so the two are correlated: the standard error
  // of the ratio comes from the paired differences.
  const MeanSe g = meanSe(gi.indirectMeans), p = meanSe(path.indirectMeans);
  std::vector<double> differences;
  for (uint32_t b = 0; b < B; ++b) differences.push_back(gi.indirectMeans[b] - path.indirectMeans[b]);
  const double ratio = g.mean / p.mean;
  const double se = meanSe(differences).se / p.mean;
  const Converged a = fromBatches(gi.indirect), ref = fromBatches(path.indirect);
  const ImageError err = compareImages(a.mean, ref.mean);
  const double expected = expectedRelMse(a, ref);
  const MeanSe gd = meanSe(gi.directMeans), pd = meanSe(path.directMeans);
  std::cout << fmt::format("{}: indirect restir-gi {:.5f} +- {:.5f}, path {:.5f} +- {:.5f}, ratio {:.4f} (se {:.4f}); "
                           "relMSE {:.4g} (expected {:.4g}); direct {:.5f} vs {:.5f}\n",
                           caseName(c), g.mean, g.se, p.mean, p.se, ratio, se, err.relMse, expected, gd.mean, pd.mean);
  RecordProperty("mean_ratio", fmt::format("{:.4f}", ratio));
  RecordProperty("ratio_se", fmt::format("{:.4f}", se));
  RecordProperty("relmse", fmt::format("{:.4g}", err.relMse));
  const bool unbiased = c.bias == passes::BiasMode::Unbiased;
  EXPECT_GT(p.mean, 0.0);
  EXPECT_NEAR(ratio, 1.0, (unbiased ? 0.01 : 0.03) + 3.0 * se);
  EXPECT_LT(se, 0.005);
  if (unbiased) {
    EXPECT_LT(err.relMse, 3.0 * expected);
  }
  EXPECT_NEAR(gd.mean, pd.mean, 4.0 * std::hypot(gd.se, pd.se) + 1e-3 * pd.mean);
}

INSTANTIATE_TEST_SUITE_P(Scenes, RestirGiConvergence,
                         ::testing::Values(GiCase{"CornellBox", passes::BiasMode::Unbiased},
                                           GiCase{"CornellBox", passes::BiasMode::Biased},
                                           GiCase{"Bleed", passes::BiasMode::Unbiased},
                                           GiCase{"Bleed", passes::BiasMode::Biased}),
                         [](const auto& p) { return caseName(p.param); });

class RestirGiReservoirs : public GpuTest {
 protected:
  // ReSTIR GI over cheap direct lighting (one power-sampled light; not under test).
  static render::RendererSettings giSettings(uint32_t width, uint32_t height) {
    render::RendererSettings rs;
    rs.width = width;
    rs.height = height;
    rs.direct.mode = passes::DirectMode::Power;
    rs.indirect.mode = passes::IndirectMode::RestirGi;
    // These tests count M through reuse; the boiling filter (on by default in biased mode)
    // would empty some reservoirs. Its own test turns it on.
    rs.restirGi.boilingFilterStrength = 0.0f;
    return rs;
  }
  // Frames 0 .. frames - 1 of a still camera.
  static void renderStill(render::Renderer& r, const scene::Camera& camera, uint32_t frames) {
    for (uint32_t f = 0; f < frames; ++f) {
      render::FrameInput in;
      in.camera = in.prevCamera = camera;
      in.frameIndex = f;
      r.render(in);
    }
  }
};

// Temporal reuse alone with a still camera: every frame streams this frame's one candidate and
// the history, so after F frames the final M is F wherever the surface was seen (M cap 20 not
// reached); W and the reconnection length are positive where a sample exists. The AOVs read
// back what the pass wrote.
TEST_F(RestirGiReservoirs, ConfidenceCountsTheFramesOfTemporalReuse) {
  const scene::Scene s = scene::loadScene("builtin:bleed");
  render::RendererSettings rs = giSettings(24, 16);
  rs.restirGi.reuse = passes::ReuseMode::Temporal;
  render::Renderer r(gpuContext(), s, rs);
  EXPECT_EQ(imageMean(r.readback(Aov::GiReservoirM)), 0.0) << "black before the pass ran";
  const uint32_t F = 6;
  renderStill(r, s.cameras.at(0), F);
  const ImageF m = r.readback(Aov::GiReservoirM), w = r.readback(Aov::GiReservoirW),
               d = r.readback(Aov::GiSampleDistance), depth = r.readback(Aov::Depth);
  size_t surfaces = 0, exact = 0, withSample = 0, consistent = 0;
  for (uint32_t y = 0; y < m.height; ++y)
    for (uint32_t x = 0; x < m.width; ++x) {
      if (depth.at(x, y)[0] <= 0.0f) continue;
      ++surfaces;
      exact += m.at(x, y)[0] == float(F);
      if (w.at(x, y)[0] > 0.0f) {
        ++withSample;
        consistent += d.at(x, y)[0] > 0.0f && d.at(x, y)[0] < 8.0f;  // inside the 4 x 3 x 4 m room
      }
    }
  EXPECT_EQ(surfaces, size_t(m.width) * m.height) << "a closed room";
  EXPECT_GE(exact, surfaces * 95 / 100);
  EXPECT_GE(withSample, surfaces * 80 / 100);
  EXPECT_EQ(consistent, withSample);
}

// gi-sample-radiance is the luminance of the L_o that gi-shade shaded. With the Lambert lobe
// alone the indirect AOV is (albedo / pi) cos V L_o W per channel, so indirect / (albedo / pi W)
// has luminance cos V lum(L_o): at most lum(L_o) (to the half floats' rounding, 2^-11 a value,
// so 1 %), and near it where the sample lies along the normal. A constant, or another channel,
// fails one of the two.
TEST_F(RestirGiReservoirs, SampleRadianceIsTheShadedSamplesLuminance) {
  const scene::Scene s = scene::loadScene("builtin:bleed");
  render::RendererSettings rs = giSettings(24, 16);
  rs.direct.lambertOnly = true;
  render::Renderer r(gpuContext(), s, rs);
  renderStill(r, s.cameras.at(0), 4);
  const ImageF ind = r.readback(Aov::Indirect), albedo = r.readback(Aov::Albedo), w = r.readback(Aov::GiReservoirW),
               l = r.readback(Aov::GiSampleRadiance);
  size_t samples = 0, withoutSampleNonZero = 0;
  double largestCosine = 0.0;
  for (uint32_t y = 0; y < ind.height; ++y)
    for (uint32_t x = 0; x < ind.width; ++x) {
      const float W = w.at(x, y)[0], lum = l.at(x, y)[0];
      if (!(W > 0.0f)) {
        withoutSampleNonZero += lum != 0.0f;
        continue;
      }
      ASSERT_TRUE(std::isfinite(lum) && lum > 0.0f) << x << "," << y;
      ++samples;
      glm::vec3 cosVL;
      for (int c = 0; c < 3; ++c) cosVL[c] = ind.at(x, y)[c] / (albedo.at(x, y)[c] * float(shared::kInvPi) * W);
      const double cosine = shared::luminance(cosVL) / lum;
      EXPECT_LE(cosine, 1.01) << x << "," << y;
      largestCosine = std::max(largestCosine, cosine);
    }
  EXPECT_GE(samples, size_t(ind.width) * ind.height * 80 / 100);
  EXPECT_EQ(withoutSampleNonZero, 0u);
  EXPECT_GT(largestCosine, 0.8);
}

// The boiling filter empties exactly the reservoirs whose pHat W is above the multiplier times
// their 16 x 16 group's mean non-zero pHat W, and leaves the others as they were. On the first
// frame, with temporal reuse alone, the filtered reservoirs are the initial ones, so a run
// without the filter (same seed, the same paths) shows every pixel's weight: with the Lambert
// lobe alone pHat W = lum(f |n.w| L_o) W = lum(indirect) where the shading ray sees x_s (it
// found it). Predicted from that run, the filtered run must have M = 0 and no indirect light
// exactly where the weight is above the threshold, and the unfiltered pixel's M and light
// elsewhere; pixels within 1 % of the threshold are left out (the indirect AOV is rgba16f), as
// are groups with a pixel whose shading ray missed x_s (weight unknown).
TEST_F(RestirGiReservoirs, BoilingFilterEmptiesReservoirsAboveTheGroupMean) {
  const scene::Scene s = scene::loadScene("builtin:bleed");
  const uint32_t G = shared::kBoilingFilterGroupSize, W = 4 * G, H = 3 * G;
  render::RendererSettings rs = giSettings(W, H);
  rs.direct.lambertOnly = true;
  rs.restirGi.reuse = passes::ReuseMode::Temporal;
  auto frame0 = [&](float strength, ImageF& indirect, ImageF& m) {
    rs.restirGi.boilingFilterStrength = strength;
    render::Renderer r(gpuContext(), s, rs);
    renderStill(r, s.cameras.at(0), 1);
    indirect = r.readback(Aov::Indirect);
    m = r.readback(Aov::GiReservoirM);
    return r.readback(Aov::GiReservoirW);
  };
  ImageF ind0, m0;
  const ImageF w0 = frame0(0.0f, ind0, m0);
  for (float strength : {1.0f, 0.7f}) {
    ImageF ind, m;
    frame0(strength, ind, m);
    const double multiplier = shared::boilingFilterMultiplier(strength);
    size_t checked = 0, emptied = 0, unknownGroups = 0;
    for (uint32_t gy = 0; gy < H / G; ++gy)
      for (uint32_t gx = 0; gx < W / G; ++gx) {
        std::vector<double> weight;
        double sum = 0.0;
        size_t nonZero = 0;
        bool unknown = false;
        for (uint32_t y = gy * G; y < (gy + 1) * G; ++y)
          for (uint32_t x = gx * G; x < (gx + 1) * G; ++x) {
            const float* c = ind0.at(x, y);
            const double wt = shared::luminance(glm::vec3(c[0], c[1], c[2]));
            unknown |= w0.at(x, y)[0] > 0.0f && !(wt > 0.0);
            weight.push_back(wt);
            sum += wt;
            nonZero += wt > 0.0;
          }
        if (unknown || nonZero == 0) {
          ++unknownGroups;
          continue;
        }
        const double threshold = multiplier * sum / double(nonZero);
        size_t i = 0;
        for (uint32_t y = gy * G; y < (gy + 1) * G; ++y)
          for (uint32_t x = gx * G; x < (gx + 1) * G; ++x, ++i) {
            if (std::abs(weight[i] - threshold) < 0.01 * threshold) continue;
            ++checked;
            if (weight[i] > threshold) {
              ++emptied;
              EXPECT_EQ(m.at(x, y)[0], 0.0f) << "strength " << strength << " at " << x << "," << y;
              EXPECT_EQ(ind.at(x, y)[0] + ind.at(x, y)[1] + ind.at(x, y)[2], 0.0f) << x << "," << y;
            } else {
              EXPECT_EQ(m.at(x, y)[0], m0.at(x, y)[0]) << "strength " << strength << " at " << x << "," << y;
              for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(ind.at(x, y)[ch], ind0.at(x, y)[ch]) << x << "," << y;
            }
          }
      }
    EXPECT_LE(unknownGroups, 1u) << "shading rays that miss their own x_s are rare";
    EXPECT_GE(checked, size_t(W) * H * 9 / 10);
    // Not vacuous: some reservoirs go, most stay (strength 1 drops everything above the mean).
    EXPECT_GT(emptied, strength == 1.0f ? checked / 10 : 5) << "strength " << strength;
    EXPECT_LT(emptied, checked / 2) << "strength " << strength;
  }
}

// Spatial reuse takes --gi-disocclusion-neighbors neighbours where temporal reuse found no
// history. On the first frame (no history anywhere) every canonical reservoir has M = 1 and so
// has each neighbour, so the final M is 1 + the accepted neighbours: at most 6 with the 5
// regular neighbours, at most 11 with 10 on disocclusion, and builtin:bleed's closed room
// accepts most of them (a 3 px radius). On the second frame the history is there: back to 5.
TEST_F(RestirGiReservoirs, DisocclusionTakesMoreSpatialNeighbours) {
  const scene::Scene s = scene::loadScene("builtin:bleed");
  render::RendererSettings rs = giSettings(32, 24);
  rs.restirGi.spatialRadius = 3.0f;
  auto maxM = [&](uint32_t disocclusion) {
    rs.restirGi.disocclusionNeighbors = disocclusion;
    render::Renderer r(gpuContext(), s, rs);
    std::vector<float> out;
    for (uint32_t f = 0; f < 2; ++f) {
      render::FrameInput in;
      in.camera = in.prevCamera = s.cameras.at(0);
      in.frameIndex = f;
      r.render(in);
      const ImageF m = r.readback(Aov::GiReservoirM);
      float mx = 0.0f;
      for (size_t p = 0; p < size_t(m.width) * m.height; ++p) mx = std::max(mx, m.rgba[p * 4]);
      out.push_back(mx);
    }
    return out;
  };
  const std::vector<float> regular = maxM(0), more = maxM(10);
  EXPECT_EQ(regular[0], 6.0f) << "1 + 5 neighbours of M 1";
  EXPECT_EQ(more[0], 11.0f) << "1 + 10 neighbours of M 1";
  EXPECT_EQ(more[1], regular[1]) << "with history, the regular 5 neighbours";
  EXPECT_EQ(regular[1], 12.0f) << "2 + 5 neighbours of M 2";
}

// The same on a floor that approaches the camera (ApproachingFloorScene, 12.5-20 % of its
// depth a frame): the depth test undoes the instance's motion, so M counts the frames.
TEST_F(RestirGiReservoirs, TemporalReuseFollowsAnInstanceMovingAlongTheView) {
  ApproachingFloorScene sc;
  render::RendererSettings rs = giSettings(24, 16);
  rs.restirGi.reuse = passes::ReuseMode::Temporal;
  render::Renderer r(gpuContext(), sc.t.scene, rs);
  for (uint32_t f = 0; f < 4; ++f) {
    render::FrameInput in;
    in.camera = in.prevCamera = sc.camera;
    in.frameIndex = f;
    in.frame = float(f);
    r.render(in);
    const ImageF m = r.readback(Aov::GiReservoirM);
    size_t exact = 0;
    for (uint32_t y = 0; y < m.height; ++y)
      for (uint32_t x = 0; x < m.width; ++x) exact += m.at(x, y)[0] == float(f + 1);
    EXPECT_EQ(exact, size_t(m.width) * m.height) << "frame " << f;
  }
}

// The default spatial radius is the same part of the image at every width: 30 px at 1920,
// 4 px at 256, never below 2 px; a radius given in pixels is kept.
TEST(RestirGiSettingsRadius, DefaultScalesWithTheImageWidth) {
  passes::RestirGiSettings s;
  EXPECT_FLOAT_EQ(s.spatialRadiusPixels(1920), 30.0f);
  EXPECT_FLOAT_EQ(s.spatialRadiusPixels(3840), 60.0f);
  EXPECT_FLOAT_EQ(s.spatialRadiusPixels(256), 4.0f);
  EXPECT_FLOAT_EQ(s.spatialRadiusPixels(64), 2.0f);
  s.spatialRadius = 7.0f;
  EXPECT_FLOAT_EQ(s.spatialRadiusPixels(256), 7.0f);
  EXPECT_FLOAT_EQ(s.spatialRadiusPixels(1920), 7.0f);
}

class RestirGiMotion : public GpuTest, public ::testing::WithParamInterface<passes::BiasMode> {};

// An orbiting camera (the --camera-path orbit of the front ends, one turn in 60 frames) over
// builtin:default with the full BRDF, jitter and reprojected accumulation: 24 frames of
// spatiotemporal GI give finite colour, indirect and GI AOVs every frame, and the indirect
// image mean of each frame stays below 3x the path tracer's mean over the same frames (a
// runaway W under motion would break it).
TEST_P(RestirGiMotion, OrbitingCameraGivesNoNaNAndNoRunaway) {
  const scene::Scene s = scene::loadScene("builtin:default");
  const scene::CameraPath orbit = scene::CameraPath::orbit(s.cameras.at(0), s.bounds(), 60.0f);
  render::RendererSettings rs;
  rs.width = 48;
  rs.height = 27;
  rs.jitter = true;
  rs.accumulate = true;
  rs.direct.mode = passes::DirectMode::Restir;
  rs.restirGi.bias = GetParam();
  rs.restirGi.spatialRadius = 8.0f;
  const uint32_t frames = 24;
  auto run = [&](passes::IndirectMode mode, std::vector<double>& means) {
    rs.indirect.mode = mode;
    render::Renderer r(gpuContext(), s, rs);
    for (uint32_t f = 0; f < frames; ++f) {
      render::FrameInput in;
      in.camera = orbit.at(s.cameras.at(0), float(f));
      in.prevCamera = orbit.at(s.cameras.at(0), float(f == 0 ? 0 : f - 1));
      in.frame = float(f);
      in.frameIndex = f;
      r.render(in);
      const ImageF ind = r.readback(Aov::Indirect);
      EXPECT_TRUE(allFinite(ind)) << "frame " << f;
      if (mode == passes::IndirectMode::RestirGi) {
        EXPECT_TRUE(allFinite(r.readback(Aov::Color))) << "frame " << f;
        EXPECT_TRUE(allFinite(r.readback(Aov::GiReservoirW))) << "frame " << f;
        EXPECT_TRUE(allFinite(r.readback(Aov::GiReservoirM))) << "frame " << f;
      }
      means.push_back(imageMean(ind));
    }
  };
  std::vector<double> gi, path;
  run(passes::IndirectMode::RestirGi, gi);
  run(passes::IndirectMode::Path, path);
  double pathMean = 0.0;
  for (double v : path) pathMean += v / double(path.size());
  const double worst = *std::max_element(gi.begin(), gi.end());
  std::cout << fmt::format("orbit ({}): indirect mean per frame, path {:.5f}; restir-gi worst frame {:.5f}, last {:.5f}\n",
                           GetParam() == passes::BiasMode::Unbiased ? "unbiased" : "biased", pathMean, worst,
                           gi.back());
  EXPECT_GT(pathMean, 0.0);
  EXPECT_LT(worst, 3.0 * pathMean);
  EXPECT_GT(gi.back(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Bias, RestirGiMotion, ::testing::Values(passes::BiasMode::Unbiased, passes::BiasMode::Biased),
                         [](const auto& p) {
                           return std::string(p.param == passes::BiasMode::Unbiased ? "Unbiased" : "Biased");
                         });

// The command line: `--indirect on` is the path tracer and prints as "path", restir-gi renders
// with its AOVs, a wrong name is rejected with exit code 2.
TEST(RestirGiCli, IndirectChoicesAndAovs) {
  const auto dir = std::filesystem::temp_directory_path() / ("restir_gi_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string bin = std::string(RESTIR_BINARY) + " render --scene builtin:bleed --width 16 --height 12 --quiet";
  const RunResult on = runCommand(bin + " --indirect on --print-settings");
  ASSERT_EQ(on.exitCode, 0) << on.output;
  EXPECT_NE(on.output.find("--indirect path\n"), std::string::npos) << on.output;
  const RunResult gi = runCommand(bin + " --indirect restir-gi --frames 3 --aov gi-reservoir-m --out " +
                                  (dir / "m.exr").string());
  ASSERT_EQ(gi.exitCode, 0) << gi.output;
  EXPECT_GT(imageMean(readExr((dir / "m.exr").string())), 1.0);
  const RunResult bad = runCommand(bin + " --indirect gi --out " + (dir / "x.exr").string());
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
  EXPECT_NE(bad.output.find("restir-gi"), std::string::npos) << bad.output;
  std::filesystem::remove_all(dir);
}


// ---- Quality measurement (not run by default) -------------------------------------------------
//
// DISABLED_: a measurement, not a test; bench/gi_quality.sh runs it (at 1080p on the GPU machine).
// For CornellBox and builtin:default, a still camera and an orbiting one (frame warmup - 1 of
// each; the orbit turns once in 720 frames), with the default settings (full BRDF, 3 reflections,
// ReSTIR DI, pixel centres): the one-frame relMSE of the indirect AOV of restir-gi and of path
// against the path tracer's indirect AOV averaged over `refFrames` frames of that frame's camera
// and animation time, and, with --denoise svgf, the relMSE of SVGF's output with each input
// against the mean lighting of the same reference frames (direct by RIS, so that reference is
// unbiased), next to the raw lighting's. The reference's own relMSE is estimated from its first
// half (relMSE(half, full) = its error). Environment: RESTIR_GI_QUALITY_SIZE (WxH, default
// 256x144), RESTIR_GI_QUALITY_REF (frames, default 128), RESTIR_GI_QUALITY_WARMUP (default 32),
// RESTIR_GI_QUALITY_SCENES (comma-separated subset of cornell,default,ml1m; default cornell,default;
// ml1m: builtin:many-lights with 1M lights), RESTIR_GI_QUALITY_BIAS
// (biased or unbiased, default the renderer's), RESTIR_GI_QUALITY_DISOCCLUSION (--gi-disocclusion-neighbors,
// default the renderer's), RESTIR_GI_QUALITY_RADIUS (--gi-spatial-radius, default the renderer's),
// RESTIR_GI_QUALITY_REUSE (--gi-reuse), RESTIR_GI_QUALITY_CAP (--gi-temporal-cap) and
// RESTIR_GI_QUALITY_BOILING (--gi-boiling-filter); RESTIR_GI_QUALITY_SVGF_SIGMA sets SVGF's
// --svgf-sigma-luminance for the ReSTIR GI runs alone.

uint32_t envUint(const char* name, uint32_t fallback) {
  const char* v = std::getenv(name);
  return v ? uint32_t(std::stoul(v)) : fallback;
}

struct QualityFrame {
  double indirectRelMse = 0.0, rawRelMse = 0.0, svgfRelMse = 0.0;
};

// The quality test's RESTIR_GI_QUALITY_DUMP: the frame's GI AOVs and the reference as EXR under
// `prefix`; the five worst pixels against the reference with what their reservoirs hold, and the
// worst one's surface; and one line with the share of pixels per confidence band of the final
// reservoir (how much history and reuse each pixel got) and its mean M and W.
void dumpGiFrame(render::Renderer& r, const ImageF& reference, const std::string& prefix) {
  std::filesystem::create_directories(std::filesystem::path(prefix).parent_path());
  const ImageF m = r.readback(Aov::GiReservoirM), w = r.readback(Aov::GiReservoirW);
  writeExr(prefix + "_indirect.exr", r.readback(Aov::Indirect));
  writeExr(prefix + "_gi_m.exr", m);
  writeExr(prefix + "_gi_w.exr", w);
  writeExr(prefix + "_reference.exr", reference);
  ImageF mView = m;  // M / 40 as grey (M 40 white, the cap 20 x 2 after spatial reuse)
  for (size_t i = 0; i < mView.rgba.size(); ++i) mView.rgba[i] = i % 4 == 3 ? 1.0f : m.rgba[i - i % 4] / 40.0f;
  writePng(prefix + "_gi_m.png", mView, PngOptions{0.0f, ToneMap::None, false});
  const float bands[] = {0.5f, 1.5f, 2.5f, 5.5f, 20.5f, 60.5f, 1e30f};
  std::vector<double> share(std::size(bands), 0.0);
  double sumM = 0.0, sumW = 0.0;
  const size_t pixels = size_t(m.width) * m.height;
  for (size_t i = 0; i < pixels; ++i) {
    const float mi = m.rgba[4 * i];
    sumM += mi;
    sumW += w.rgba[4 * i];
    share[size_t(std::lower_bound(std::begin(bands), std::end(bands), mi) - std::begin(bands))] += 1.0 / double(pixels);
  }
  // The five pixels of largest relative squared error (core/metrics.h e_i) and what their
  // reservoirs hold: a firefly's M and W tell whether reuse spread it or one sample made it.
  const ImageF ind = r.readback(Aov::Indirect), dist = r.readback(Aov::GiSampleDistance),
               radiance = r.readback(Aov::GiSampleRadiance);
  std::vector<std::pair<double, size_t>> e(pixels);
  double sumE = 0.0;
  for (size_t i = 0; i < pixels; ++i) {
    e[i] = {pixelRelativeError(&ind.rgba[4 * i], &reference.rgba[4 * i]), i};
    sumE += e[i].first;
  }
  const size_t worst = std::min<size_t>(5, pixels);
  std::partial_sort(e.begin(), e.begin() + ptrdiff_t(worst), e.end(), std::greater<>());
  for (size_t k = 0; k < worst; ++k) {
    const size_t i = e[k].second;
    const auto mean3 = [&](const ImageF& im) { return (im.rgba[4 * i] + im.rgba[4 * i + 1] + im.rgba[4 * i + 2]) / 3.0; };
    std::cout << fmt::format("gi-dump {} worst {}: ({}, {}) share {:.4f}, test {:.4g}, reference {:.4g}, M {:.2f}, W {:.4g}, "
                             "sample distance {:.4g}, L_o luminance {:.4g}\n",
                             prefix, k, i % m.width, i / m.width, e[k].first / sumE, mean3(ind), mean3(reference),
                             m.rgba[4 * i], w.rgba[4 * i], dist.rgba[4 * i], radiance.rgba[4 * i]);
  }
  if (pixels > 0) {
    // The worst pixel's surface (G-buffer AOVs).
    const size_t i = e[0].second;
    const ImageF pos = r.readback(Aov::Position), nrm = r.readback(Aov::Normal), alb = r.readback(Aov::Albedo),
                 rough = r.readback(Aov::Roughness), metal = r.readback(Aov::Metalness);
    const auto v3 = [&](const ImageF& im) { return fmt::format("({:.3f}, {:.3f}, {:.3f})", im.rgba[4 * i], im.rgba[4 * i + 1], im.rgba[4 * i + 2]); };
    std::cout << fmt::format("gi-dump {} worst 0 surface: position {}, normal {}, albedo {}, roughness {:.3f}, metalness {:.3f}\n",
                             prefix, v3(pos), v3(nrm), v3(alb), rough.rgba[4 * i], metal.rgba[4 * i]);
  }
  std::cout << fmt::format("gi-dump {}: mean M {:.4f}, mean W {:.5g}; share M<=0.5 {:.4f}, <=1.5 {:.4f}, <=2.5 {:.4f}, "
                           "<=5.5 {:.4f}, <=20.5 {:.4f}, <=60.5 {:.4f}, more {:.4f}\n",
                           prefix, sumM / double(pixels), sumW / double(pixels), share[0], share[1], share[2], share[3],
                           share[4], share[5], share[6]);
}

TEST(RestirGiQuality, DISABLED_IndirectRelMseAgainstPathTracer) {
  uint32_t W = 256, H = 144;
  if (const char* size = std::getenv("RESTIR_GI_QUALITY_SIZE")) {
    ASSERT_EQ(std::sscanf(size, "%ux%u", &W, &H), 2) << "RESTIR_GI_QUALITY_SIZE=" << size << ": expected WxH";
  }
  const uint32_t refFrames = envUint("RESTIR_GI_QUALITY_REF", 128), warmup = envUint("RESTIR_GI_QUALITY_WARMUP", 32);
  const std::string scenes = std::getenv("RESTIR_GI_QUALITY_SCENES") ? std::getenv("RESTIR_GI_QUALITY_SCENES")
                                                                     : "cornell,default";
  passes::BiasMode giBias = render::RendererSettings{}.restirGi.bias;
  if (const char* bias = std::getenv("RESTIR_GI_QUALITY_BIAS")) {
    ASSERT_TRUE(std::string(bias) == "biased" || std::string(bias) == "unbiased")
        << "RESTIR_GI_QUALITY_BIAS=" << bias << ": expected biased or unbiased";
    giBias = std::string(bias) == "biased" ? passes::BiasMode::Biased : passes::BiasMode::Unbiased;
  }
  const uint32_t disocclusion = envUint("RESTIR_GI_QUALITY_DISOCCLUSION", render::RendererSettings{}.restirGi.disocclusionNeighbors);
  const float radius = std::getenv("RESTIR_GI_QUALITY_RADIUS") ? std::stof(std::getenv("RESTIR_GI_QUALITY_RADIUS"))
                                                               : render::RendererSettings{}.restirGi.spatialRadius;
  // RESTIR_GI_QUALITY_CAMERA: still, moving or both (default). RESTIR_GI_QUALITY_DUMP: a folder
  // to write the measured ReSTIR GI frame's indirect, gi-reservoir-m and gi-reservoir-w AOVs and
  // the reference to (EXR), for comparing one frame across devices; each dump also prints the
  // confidence's histogram ("gi-dump" line), which the random streams move only through the
  // spatial neighbours drawn and the reservoirs the boiling filter empties.
  const std::string camera = std::getenv("RESTIR_GI_QUALITY_CAMERA") ? std::getenv("RESTIR_GI_QUALITY_CAMERA") : "both";
  ASSERT_TRUE(camera == "both" || camera == "still" || camera == "moving") << "RESTIR_GI_QUALITY_CAMERA=" << camera;
  const char* dump = std::getenv("RESTIR_GI_QUALITY_DUMP");
  // RESTIR_GI_QUALITY_SEEDS: measured runs per camera (--seed 0 .. N-1), errors averaged.
  const uint32_t seeds = std::max(1u, envUint("RESTIR_GI_QUALITY_SEEDS", 1));
  for (const std::string name : {"cornell", "default", "ml1m"}) {
    if (scenes.find(name) == std::string::npos) continue;
    scene::Scene s;
    if (name == "cornell") {
      const auto dir = sharedScenesDir();
      if (!dir) {
        std::cout << "cornell: shared scenes not found, skipped\n";
        continue;
      }
      s = scene::loadScene((*dir / "CornellBox/glTF/cornellBox.gltf").string());
    } else if (name == "ml1m") {
      scene::LoadOptions options;
      options.builtinLights = 1000000;
      s = scene::loadScene("builtin:many-lights", options);
    } else {
      s = scene::loadScene("builtin:default");
    }
    const scene::Camera base = s.cameras.at(0);
    // A slow orbit (half a degree a frame, 15.5 degrees at frame 31): CornellBox's camera leaves
    // the box's open side at --camera-path orbit's default speed (3 degrees a frame).
    const scene::CameraPath orbit = scene::CameraPath::orbit(base, s.bounds(), 720.0f);
    for (const bool moving : {false, true}) {
      if (camera != "both" && camera != (moving ? "moving" : "still")) continue;
      const uint32_t last = warmup - 1;
      auto cameraAt = [&](uint32_t f) { return moving ? orbit.at(base, float(f)) : base; };
      render::RendererSettings rs;
      rs.width = W;
      rs.height = H;
      // Reference: the path tracer at frame `last`'s camera and time, RIS direct lighting.
      rs.direct.mode = passes::DirectMode::Ris;
      rs.indirect.mode = passes::IndirectMode::Path;
      ImageF refIndirect(W, H), refLighting(W, H), halfIndirect(W, H);
      {
        render::Renderer r(gpuContext(), s, rs);
        for (uint32_t f = 0; f < refFrames; ++f) {
          render::FrameInput in;
          in.camera = in.prevCamera = cameraAt(last);
          in.frame = float(last);
          in.frameIndex = 7919 + f;
          r.render(in);
          const ImageF ind = r.readback(Aov::Indirect), lit = r.readback(Aov::Denoised);
          for (size_t i = 0; i < refIndirect.rgba.size(); ++i) {
            refIndirect.rgba[i] += ind.rgba[i] / float(refFrames);
            refLighting.rgba[i] += lit.rgba[i] / float(refFrames);
            if (f < refFrames / 2) halfIndirect.rgba[i] += ind.rgba[i] / float(refFrames / 2);
          }
        }
      }
      const double refError = compareImages(halfIndirect, refIndirect).relMse;
      // The measured frame of each mode, with SVGF on (its input, the indirect AOV, is the same).
      rs.direct.mode = passes::DirectMode::Restir;
      rs.denoise.mode = passes::DenoiseMode::Svgf;
      rs.restirGi.bias = giBias;
      rs.restirGi.disocclusionNeighbors = disocclusion;
      rs.restirGi.spatialRadius = radius;
      if (const char* reuse = std::getenv("RESTIR_GI_QUALITY_REUSE")) {
        ASSERT_TRUE(settings::parseChoice(reuse, rs.restirGi.reuse, settings::Choices<passes::ReuseMode>(passes::kReuseModeChoices)).empty())
            << "RESTIR_GI_QUALITY_REUSE=" << reuse;
      }
      if (const char* cap = std::getenv("RESTIR_GI_QUALITY_CAP")) rs.restirGi.temporalCap = std::stof(cap);
      if (const char* boil = std::getenv("RESTIR_GI_QUALITY_BOILING")) rs.restirGi.boilingFilterStrength = std::stof(boil);
      QualityFrame q[2];
      double worstShare[2] = {0.0, 0.0};
      std::string perSeed[2];
      // Frames 0..last of one indirect mode; the renderer is left at the last one.
      const auto renderFrames = [&](render::Renderer& r) {
        for (uint32_t f = 0; f <= last; ++f) {
          render::FrameInput in;
          in.camera = cameraAt(f);
          in.prevCamera = cameraAt(f == 0 ? 0 : f - 1);
          in.frame = moving ? float(f) : float(last);
          in.frameIndex = f;
          r.render(in);
        }
      };
      // The measured frame's errors, averaged over `seeds` independent runs (--seed 0, 1, ...):
      // one 1080p frame's relMSE is often one firefly's (the worst pixel's share is printed).
      for (uint32_t seed = 0; seed < seeds; ++seed) {
        rs.seed = seed;
        rs.denoise.mode = passes::DenoiseMode::Svgf;
        for (int m = 0; m < 2; ++m) {
          rs.indirect.mode = m == 0 ? passes::IndirectMode::Path : passes::IndirectMode::RestirGi;
          // RESTIR_GI_QUALITY_SVGF_SIGMA: SVGF's sigma_l with ReSTIR GI's input only (its
          // variance estimate sees less than GI's correlated frames carry).
          rs.denoise.svgf.sigmaLuminance = render::RendererSettings{}.denoise.svgf.sigmaLuminance;
          if (const char* sigma = std::getenv("RESTIR_GI_QUALITY_SVGF_SIGMA"); sigma && m == 1) {
            rs.denoise.svgf.sigmaLuminance = std::stof(sigma);
          }
          render::Renderer r(gpuContext(), s, rs);
          renderFrames(r);
          const ImageF ind = r.readback(Aov::Indirect);
          EXPECT_TRUE(allFinite(ind));
          const ImageError e = compareImages(ind, refIndirect);
          q[m].indirectRelMse += e.relMse / seeds;
          worstShare[m] += e.pixelRelMseMax / (e.relMse * double(W) * H) / seeds;
          perSeed[m] += fmt::format("{}{:.4g}", seed == 0 ? "" : " ", e.relMse);
          q[m].svgfRelMse += compareImages(r.readback(Aov::Denoised), refLighting).relMse / seeds;
          if (dump && m == 1) {
            dumpGiFrame(r, refIndirect, fmt::format("{}/{}_{}{}", dump, name, moving ? "moving" : "still",
                                                    seed == 0 ? "" : fmt::format("_seed{}", seed)));
          }
        }
        // The raw lighting (no denoiser) of the same frames.
        rs.denoise.mode = passes::DenoiseMode::None;
        for (int m = 0; m < 2; ++m) {
          rs.indirect.mode = m == 0 ? passes::IndirectMode::Path : passes::IndirectMode::RestirGi;
          render::Renderer r(gpuContext(), s, rs);
          renderFrames(r);
          q[m].rawRelMse += compareImages(r.readback(Aov::Denoised), refLighting).relMse / seeds;
        }
      }
      std::string line = fmt::format(
          "gi-quality {} {} {}x{} frame {} gi-bias {}: indirect relMSE path {:.4g}, restir-gi {:.4g} (ratio {:.2f}); "
          "lighting raw path {:.4g}, restir-gi {:.4g}; svgf path {:.4g}, restir-gi {:.4g} (ratio {:.2f}); "
          "reference error {:.3g} ({} frames)",
          name, moving ? "moving" : "still", W, H, last, giBias == passes::BiasMode::Biased ? "biased" : "unbiased", q[0].indirectRelMse, q[1].indirectRelMse,
          q[0].indirectRelMse / q[1].indirectRelMse, q[0].rawRelMse, q[1].rawRelMse, q[0].svgfRelMse,
          q[1].svgfRelMse, q[0].svgfRelMse / q[1].svgfRelMse, refError, refFrames);
      line += fmt::format("; worst pixel's share path {:.3f}, restir-gi {:.3f}", worstShare[0], worstShare[1]);
      if (seeds > 1) line += fmt::format("; {} seeds, indirect path {}, restir-gi {}", seeds, perSeed[0], perSeed[1]);
      std::cout << line << std::endl;
      RecordProperty(fmt::format("{}_{}", name, moving ? "moving" : "still"), line);
    }
  }
}

// SVGF's variance estimate with each indirect input (issue 16, "measure whether its variance
// estimate still holds"). SVGF steers its edge-stopping by the luminance variance of the
// demodulated lighting it estimates from temporal moments (Schied 2017, Section 4.2). With one
// independent path per frame those moments see independent samples; ReSTIR GI's frames are
// correlated by temporal reuse, so the moments may see less variance than one frame carries.
// Measured: R independent runs (disjoint random streams) of frame K of a still camera on
// builtin:bleed; the per-pixel variance over the runs of the demodulated lighting luminance (no
// denoiser), against SVGF's `variance` AOV at frame K of the same runs; means over the pixels.
// Environment: RESTIR_SVGF_VARIANCE_RUNS (default 16), RESTIR_SVGF_VARIANCE_FRAME (K, default 15).
TEST(RestirGiSvgf, DISABLED_VarianceEstimateAgainstMeasured) {
  const uint32_t runs = envUint("RESTIR_SVGF_VARIANCE_RUNS", 16), last = envUint("RESTIR_SVGF_VARIANCE_FRAME", 15);
  const scene::Scene s = scene::loadScene("builtin:bleed");
  constexpr uint32_t W = 64, H = 48;
  for (const passes::IndirectMode mode : {passes::IndirectMode::Path, passes::IndirectMode::RestirGi}) {
    std::vector<MeanVar> measured(size_t(W) * H);
    double estimated = 0.0;
    for (uint32_t run = 0; run < runs; ++run) {
      for (const bool svgf : {false, true}) {
        render::RendererSettings rs;
        rs.width = W;
        rs.height = H;
        rs.indirect.mode = mode;
        rs.denoise.mode = svgf ? passes::DenoiseMode::Svgf : passes::DenoiseMode::None;
        render::Renderer r(gpuContext(), s, rs);
        for (uint32_t f = 0; f <= last; ++f) {
          render::FrameInput in;
          in.camera = in.prevCamera = s.cameras.at(0);
          in.frameIndex = 100000 * run + f;
          r.render(in);
        }
        if (svgf) {
          estimated += imageMean(r.readback(Aov::Variance)) / runs;  // the AOV repeats x in rgb
          continue;
        }
        const ImageF lighting = r.readback(Aov::Denoised), albedo = r.readback(Aov::Albedo);
        for (size_t p = 0; p < measured.size(); ++p) {
          const glm::vec3 a = shared::demodulationAlbedo(glm::vec3(albedo.rgba[p * 4], albedo.rgba[p * 4 + 1],
                                                                   albedo.rgba[p * 4 + 2]));
          const glm::vec3 c(lighting.rgba[p * 4], lighting.rgba[p * 4 + 1], lighting.rgba[p * 4 + 2]);
          measured[p].add(shared::luminance(c / a));
        }
      }
    }
    double variance = 0.0;
    for (const MeanVar& m : measured) variance += m.variance() / double(measured.size());
    const std::string line = fmt::format(
        "svgf-variance {} {}x{} frame {} ({} runs): SVGF's estimate {:.4g}, measured per-frame variance {:.4g}, "
        "ratio {:.3f}",
        mode == passes::IndirectMode::Path ? "path" : "restir-gi", W, H, last, runs, estimated, variance,
        estimated / variance);
    std::cout << line << std::endl;
    RecordProperty(mode == passes::IndirectMode::Path ? "path" : "restir_gi", line);
    EXPECT_GT(variance, 0.0);
  }
}

}  // namespace
}  // namespace restir::test
