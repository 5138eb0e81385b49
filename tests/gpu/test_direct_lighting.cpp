// ReSTIR direct lighting (src/passes/restir) against closed forms and against each other:
// analytic scenes in every mode, convergence of unbiased ReSTIR to light sampling on a
// many-light room, the error ordering of the modes at equal frame count, a moving camera, and
// the shadowed / reservoir AOVs. Tolerances come from sample counts (see each test's comment).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "common/test_paths.h"
#include "core/metrics.h"
#include "gpu_test_util.h"
#include "scene/camera_path.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

using passes::BiasMode;
using passes::DirectMode;
using passes::ReuseMode;
using render::Aov;

constexpr double kPi = 3.14159265358979323846;

// ---- Modes ------------------------------------------------------------------------------------

struct ModeCase {
  const char* name;
  DirectMode mode;
  ReuseMode reuse;
  BiasMode bias;
  bool visibilityReuse;
  passes::LightTiles lightTiles = passes::LightTiles::Auto;
};

const ModeCase kUniform{"Uniform", DirectMode::Uniform, ReuseMode::None, BiasMode::Biased, true};
const ModeCase kPower{"Power", DirectMode::Power, ReuseMode::None, BiasMode::Biased, true};
const ModeCase kRis{"Ris", DirectMode::Ris, ReuseMode::None, BiasMode::Biased, true};
const ModeCase kRestirBiased{"RestirSpatiotemporalBiased", DirectMode::Restir, ReuseMode::Spatiotemporal,
                             BiasMode::Biased, true};
const ModeCase kRestirUnbiased{"RestirSpatiotemporalUnbiased", DirectMode::Restir, ReuseMode::Spatiotemporal,
                               BiasMode::Unbiased, true};
const ModeCase kRestirUnbiasedNoVis{"RestirSpatiotemporalUnbiasedNoVisibilityReuse", DirectMode::Restir,
                                    ReuseMode::Spatiotemporal, BiasMode::Unbiased, false};
const ModeCase kRestirTemporalUnbiased{"RestirTemporalUnbiased", DirectMode::Restir, ReuseMode::Temporal,
                                       BiasMode::Unbiased, true};

const ModeCase kRisNoTiles{"RisNoTiles", DirectMode::Ris, ReuseMode::None, BiasMode::Biased, true,
                           passes::LightTiles::Off};
const ModeCase kRisTiles{"RisTiles", DirectMode::Ris, ReuseMode::None, BiasMode::Biased, true, passes::LightTiles::On};

void PrintTo(const ModeCase& m, std::ostream* os) { *os << m.name; }

render::RendererSettings settingsFor(uint32_t w, uint32_t h, const ModeCase& m, bool lambert) {
  render::RendererSettings s;
  s.width = w;
  s.height = h;
  s.jitter = false;
  s.accumulate = false;
  s.direct.mode = m.mode;
  s.direct.reuse = m.reuse;
  s.direct.bias = m.bias;
  s.direct.visibilityReuse = m.visibilityReuse;
  s.direct.lightTiles = m.lightTiles;
  s.direct.lambertOnly = lambert;
  return s;
}

render::FrameInput stillInput(const scene::Camera& c, uint32_t frameIndex, float time = 0.0f) {
  render::FrameInput in;
  in.camera = c;
  in.prevCamera = c;
  in.frameIndex = frameIndex;
  in.frame = time;
  return in;
}

// Renders frames first .. first + count - 1 of a still camera (animation time `time`) with a
// fresh Renderer (so no history is shared with any other call) and calls onFrame(renderer, i)
// after frame i.
void renderStill(const scene::Scene& s, const scene::Camera& cam, const render::RendererSettings& rs, uint32_t first,
                 uint32_t count, const std::function<void(const render::Renderer&, uint32_t)>& onFrame,
                 float time = 0.0f) {
  render::Renderer r(gpuContext(), s, rs);
  for (uint32_t i = 0; i < count; ++i) {
    r.render(stillInput(cam, first + i, time));
    onFrame(r, i);
  }
}



// Per-pixel, per-channel running sums of x and x^2 (double) over frames or batches.
struct PixelStats {
  uint32_t width = 0, height = 0, n = 0;
  std::vector<double> sum, sum2;
  PixelStats(uint32_t w, uint32_t h) : width(w), height(h), sum(size_t(w) * h * 3, 0.0), sum2(size_t(w) * h * 3, 0.0) {}
  void add(const ImageF& img) {
    for (size_t p = 0; p < size_t(width) * height; ++p)
      for (int c = 0; c < 3; ++c) {
        const double v = img.rgba[p * 4 + size_t(c)];
        sum[p * 3 + size_t(c)] += v;
        sum2[p * 3 + size_t(c)] += v * v;
      }
    ++n;
  }
  void add(const std::vector<double>& values) {  // 3 per pixel
    for (size_t i = 0; i < values.size(); ++i) {
      sum[i] += values[i];
      sum2[i] += values[i] * values[i];
    }
    ++n;
  }
  double mean(size_t i) const { return sum[i] / n; }
  // Unbiased sample variance of one sample.
  double variance(size_t i) const {
    const double m = mean(i);
    return std::max(0.0, (sum2[i] - n * m * m) / (n - 1));
  }
  ImageF meanImage() const {
    ImageF img(width, height);
    for (size_t p = 0; p < size_t(width) * height; ++p) {
      for (int c = 0; c < 3; ++c) img.rgba[p * 4 + size_t(c)] = float(mean(p * 3 + size_t(c)));
      img.rgba[p * 4 + 3] = 1.0f;
    }
    return img;
  }
  std::vector<double> means() const {
    std::vector<double> m(sum.size());
    for (size_t i = 0; i < m.size(); ++i) m[i] = mean(i);
    return m;
  }
};

double meanOf(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }
double sampleSd(const std::vector<double>& v) {
  const double m = meanOf(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

// ---- Closed forms (double precision, independent of the shaders) ------------------------------

// KHR_lights_punctual spot cone written from the extension's text: t = clamp((cos a - cos outer) /
// max(0.001, cos inner - cos outer), 0, 1), attenuation t^2, a = angle between the spot axis
// and the light-to-point direction. Returns t.
double spotT(const scene::PunctualLight& l, glm::dvec3 lightToPoint) {
  const double cosA = glm::dot(glm::normalize(glm::dvec3(l.direction)), glm::normalize(lightToPoint));
  const double cosOuter = std::cos(double(l.outerConeAngle)), cosInner = std::cos(double(l.innerConeAngle));
  return std::clamp((cosA - cosOuter) / std::max(0.001, cosInner - cosOuter), 0.0, 1.0);
}

// Reflected radiance of a white Lambertian point x (normal n) lit by a punctual light:
// (1/pi) I cos(theta) / d^2 (x t^2 for a spot); directional: (1/pi) E cos(theta).
double punctualRadiance(const scene::PunctualLight& l, glm::dvec3 x, glm::dvec3 n) {
  const double I = double(l.intensity) * double(l.color.g);
  if (l.type == scene::PunctualLight::Type::Directional) {
    return std::max(0.0, glm::dot(n, -glm::normalize(glm::dvec3(l.direction)))) * I / kPi;
  }
  const glm::dvec3 toLight = glm::dvec3(l.position) - x;
  const double d2 = glm::dot(toLight, toLight);
  const double cosTheta = glm::dot(n, toLight) / std::sqrt(d2);
  if (cosTheta <= 0.0) return 0.0;
  double L = I * cosTheta / (kPi * d2);
  if (l.type == scene::PunctualLight::Type::Spot) {
    const double t = spotT(l, -toLight);
    L *= t * t;
  }
  return L;
}

// Form factor from a point to an a x b rectangle in a parallel plane at height h, the point
// under one corner (Howell's catalogue, C-11): (1/2pi) [A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) +
// B/sqrt(1+B^2) atan(A/sqrt(1+B^2))], A = a/h, B = b/h.
double cornerFormFactor(double a, double b, double h) {
  const double A = a / h, B = b / h;
  const double sa = std::sqrt(1 + A * A), sb = std::sqrt(1 + B * B);
  return (A / sa * std::atan(B / sa) + B / sb * std::atan(A / sb)) / (2 * kPi);
}
// Signed corner term, so that any axis-aligned rectangle [x1,x2] x [z1,z2] (relative to the
// point) is G(x2,z2) - G(x1,z2) - G(x2,z1) + G(x1,z1).
double signedCorner(double a, double b, double h) {
  return (a < 0 ? -1 : 1) * (b < 0 ? -1 : 1) * cornerFormFactor(std::abs(a), std::abs(b), h);
}
// Radiance of a white Lambertian ground point (X, 0, Z) under a Lambertian emitter rectangle
// [x1,x2] x [z1,z2] at height h with radiance Le, facing down: L = Le F (E = pi Le F, L = E/pi).
double squareRadiance(double X, double Z, double x1, double x2, double z1, double z2, double h, double Le) {
  const double a1 = x1 - X, a2 = x2 - X, b1 = z1 - Z, b2 = z2 - Z;
  return Le * (signedCorner(a2, b2, h) - signedCorner(a1, b2, h) - signedCorner(a2, b1, h) + signedCorner(a1, b1, h));
}

struct EmitterRect {
  double x1 = 1e30, x2 = -1e30, z1 = 1e30, z2 = -1e30, h = 0, Le = 0;
};

// The emitter of EmissiveSquareOverPlane, read from the loaded scene's emissive triangles.
EmitterRect emitterRect(const scene::Scene& s) {
  EmitterRect r;
  for (const auto& t : s.emissiveTriangles) {
    for (const glm::vec3& p : {t.p0, t.p1, t.p2}) {
      r.x1 = std::min(r.x1, double(p.x));
      r.x2 = std::max(r.x2, double(p.x));
      r.z1 = std::min(r.z1, double(p.z));
      r.z2 = std::max(r.z2, double(p.z));
      r.h = double(p.y);
    }
    r.Le = double(t.emission.g);
  }
  return r;
}

// ---- Analytic scenes --------------------------------------------------------------------------

constexpr uint32_t kAnalyticSize = 64;

struct AnalyticPixel {
  double expected = 0.0;
  double groundRadius = 0.0;  // distance of the hit point from the point under the light (m)
  bool inEdgeBand = false;    // spot: 0 < t < 1 (steep falloff, float rounding dominates)
};

std::vector<AnalyticPixel> analyticExpectation(const scene::Scene& s, uint32_t w, uint32_t h) {
  const scene::Camera& cam = s.cameras.at(0);
  const DCamera dc(cam, w, h);
  const EmitterRect rect = emitterRect(s);
  std::vector<AnalyticPixel> out(size_t(w) * h);
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      glm::dvec3 hit;
      EXPECT_TRUE(intersectPlane(dc.position, dc.ray({x + 0.5, y + 0.5}, {double(w), double(h)}), {0, 1, 0}, 0.0, hit));
      AnalyticPixel& a = out[size_t(y) * w + x];
      a.groundRadius = std::hypot(hit.x, hit.z);
      if (!s.punctualLights.empty()) {
        const auto& l = s.punctualLights[0];
        a.expected = punctualRadiance(l, hit, {0, 1, 0});
        if (l.type == scene::PunctualLight::Type::Spot) {
          const double t = spotT(l, hit - glm::dvec3(l.position));
          a.inEdgeBand = t > 0.0 && t < 1.0 && l.innerConeAngle > 0.5f;
        }
      } else {
        a.expected = squareRadiance(hit.x, hit.z, rect.x1, rect.x2, rect.z1, rect.z2, rect.h, rect.Le);
      }
    }
  }
  return out;
}

struct Region {
  const char* name;
  double rMin, rMax;  // ground radius (m)
};

// Mean of rendered and expected over the pixels whose ground radius lies in [rMin, rMax).
std::pair<double, double> regionMeans(const ImageF& img, const std::vector<AnalyticPixel>& ex, Region r) {
  double a = 0, b = 0;
  size_t n = 0;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) {
      const AnalyticPixel& e = ex[size_t(y) * img.width + x];
      if (e.groundRadius < r.rMin || e.groundRadius >= r.rMax) continue;
      a += rgbMean(img.at(x, y));
      b += e.expected;
      ++n;
    }
  EXPECT_GT(n, 20u) << r.name << ": region too small";
  return {a / double(n), b / double(n)};
}

const char* const kAnalyticScenes[] = {"PointOverPlane", "SpotOverPlane", "SpotHardOverPlane", "DirectionalOverPlane",
                                       "EmissiveSquareOverPlane"};
const ModeCase kAnalyticModes[] = {kUniform, kPower, kRis, kRestirBiased, kRestirUnbiased, kRestirUnbiasedNoVis};

scene::Scene loadAnalytic(const std::filesystem::path& dir, const std::string& name) {
  return scene::loadScene((dir / "AnalyticLightTests" / name / (name + ".gltf")).string());
}

class DirectAnalytic : public GpuTest, public ::testing::WithParamInterface<std::tuple<const char*, ModeCase>> {};

// Every mode against the closed form (white Lambertian ground, lambertOnly, pixel centres).
//
// One delta light (point, spot, directional): every estimator is exact, not merely unbiased.
// Uniform/power pick the one light with p = 1, W = 1; RIS streams M copies of the same light, so
// W = wSum / pHat = 1 up to float rounding; reuse streams w_i = m_i pHat W_i = m_i pHat, so
// W = sum of the m_i of the inputs holding the light, and the MIS weights (balance heuristic,
// pairwise MIS) sum to 1 over the inputs whose target is non-zero there, which are exactly the
// inputs holding it. So after 2 frames (the second one has a valid temporal history) every pixel
// must match to float precision: we allow 1e-3 relative (+1e-6 absolute for the dark outside of
// the cone), except in the 0.0012 rad band of the hard spot's falloff, where the float cone
// maths (slope 1000 per unit cosine) is not that precise. That includes biased mode on the spot
// scenes, where the cone (16.6 px in radius at 64 x 64) is smaller than the 32 px spatial
// radius: a neighbour outside it has pHat = 0 for the light, so pairwise MIS gives it no weight
// (the 1/M weights before pairwise MIS counted its M and lost ~57 % of the energy; DirectBias).
//
// The emissive square is noisy in every mode. B independent batches (a fresh Renderer each, so
// no temporal history crosses batches, and disjoint frame indices, so disjoint random streams)
// of L frames each give B independent estimates of the region mean; their spread gives the
// standard error of the overall mean without any assumption about the correlation between
// pixels (spatial reuse) or between frames of one batch (temporal reuse). We assert
// |error| < 1 % and that 1 % is at least 4 standard errors, so a 1 % bias would be detected.
TEST_P(DirectAnalytic, MatchesClosedForm) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const std::string sceneName = std::get<0>(GetParam());
  const ModeCase mode = std::get<1>(GetParam());
  const scene::Scene s = loadAnalytic(dir, sceneName);
  const uint32_t W = kAnalyticSize, H = kAnalyticSize;
  const std::vector<AnalyticPixel> ex = analyticExpectation(s, W, H);
  const render::RendererSettings rs = settingsFor(W, H, mode, /*lambert=*/true);
  const bool spot = !s.punctualLights.empty() && s.punctualLights[0].type == scene::PunctualLight::Type::Spot;

  std::vector<Region> regions = {{"centre", 0.0, 0.75}};
  if (spot) regions.push_back({"ring inside the cone", 0.9, 1.3});

  if (!s.punctualLights.empty()) {
    ImageF img;
    renderStill(s, s.cameras[0], rs, 0, 2, [&](const render::Renderer& r, uint32_t) { img = r.readback(Aov::Direct); });
    ASSERT_TRUE(allFinite(img));
    double worst = 0.0;
    for (uint32_t y = 0; y < H; ++y)
      for (uint32_t x = 0; x < W; ++x) {
        const AnalyticPixel& e = ex[size_t(y) * W + x];
        const double v = rgbMean(img.at(x, y));
        if (e.inEdgeBand) continue;
        const double err = std::abs(v - e.expected);
        worst = std::max(worst, err / std::max(e.expected, 1e-3));
        ASSERT_LE(err, 1e-3 * e.expected + 1e-6) << x << "," << y << " expected " << e.expected;
      }
    for (const Region& reg : regions) {
      auto [a, b] = regionMeans(img, ex, reg);
      std::cout << fmt::format("[ {} / {} ] {}: rendered {:.6f} expected {:.6f} ratio {:.6f}\n", sceneName, mode.name,
                               reg.name, a, b, a / b);
      EXPECT_NEAR(a / b, 1.0, 1e-3) << reg.name;
    }
    RecordProperty("worst_pixel_rel_error", fmt::format("{:.3g}", worst));
    return;
  }

  // Emissive square. Larger region than the brief's "small central region": the test uses
  // the exact per-pixel closed form, so it need not rely on the centre value (see
  // DirectAnalyticClosedForm.EmissiveSquareCentreValue for the check of that claim).
  const Region reg{"central 0.6 m", 0.0, 0.6};
  const uint32_t kBatches = 8, kFramesPerBatch = 4;
  std::vector<double> batchRatios;
  for (uint32_t b = 0; b < kBatches; ++b) {
    double sumA = 0.0, sumB = 0.0;
    renderStill(s, s.cameras[0], rs, b * kFramesPerBatch, kFramesPerBatch, [&](const render::Renderer& r, uint32_t) {
      const ImageF img = r.readback(Aov::Direct);
      ASSERT_TRUE(allFinite(img));
      auto [a, e] = regionMeans(img, ex, reg);
      sumA += a;
      sumB += e;
    });
    batchRatios.push_back(sumA / sumB);
  }
  const double ratio = meanOf(batchRatios);
  const double se = sampleSd(batchRatios) / std::sqrt(double(kBatches));
  std::cout << fmt::format("[ {} / {} ] {}: ratio {:.5f} +- {:.5f} (standard error, {} batches x {} frames)\n",
                           sceneName, mode.name, reg.name, ratio, se, kBatches, kFramesPerBatch);
  RecordProperty("ratio", fmt::format("{:.5f}", ratio));
  RecordProperty("standard_error", fmt::format("{:.5f}", se));
  EXPECT_NEAR(ratio, 1.0, 0.01);
  EXPECT_LE(4.0 * se, 0.01) << "the test has too little power: use more batches or frames";
}

std::string analyticName(const ::testing::TestParamInfo<DirectAnalytic::ParamType>& info) {
  return std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(, DirectAnalytic,
                         ::testing::Combine(::testing::ValuesIn(kAnalyticScenes), ::testing::ValuesIn(kAnalyticModes)),
                         analyticName);

// The README's expected centre value of EmissiveSquareOverPlane (0.23946) follows from the
// closed form, and the claim that a "small central region" varies by less than 1e-4: the
// closed form falls by 1e-4 (relative) at a ground radius of only ~9.4 mm, i.e. inside the
// central 2 x 2 pixels only for images wider than ~192 px (camera 0.9 m above the ground,
// 90 degree field of view: 1.8 m across). At 64 x 64 the centre pixels already differ by
// 4.6e-4, so the analytic tests use the exact per-pixel value instead.
class DirectAnalyticClosedForm : public GpuTest {};

TEST_F(DirectAnalyticClosedForm, EmissiveSquareCentreValue) {
  const double centre = squareRadiance(0, 0, -0.5, 0.5, -0.5, 0.5, 1.0, 1.0);
  EXPECT_NEAR(centre, 0.2394564704607735, 1e-12);
  double r = 0.0;
  while ((centre - squareRadiance(r, 0, -0.5, 0.5, -0.5, 0.5, 1.0, 1.0)) / centre < 1e-4) r += 1e-4;
  RecordProperty("radius_of_1e-4_variation_m", fmt::format("{:.4f}", r));
  EXPECT_NEAR(r, 0.0094, 0.0005);
  const double pixel = 1.8 / 64;  // the central pixel centres at 64 x 64 are pixel/2 off each axis
  const double offCentre = squareRadiance(pixel / 2, pixel / 2, -0.5, 0.5, -0.5, 0.5, 1.0, 1.0);
  EXPECT_GT((centre - offCentre) / centre, 1e-4);
}

// ---- Biased energy loss -------------------------------------------------------------------------

// Biased spatiotemporal reuse (MIS weights from unshadowed targets) against unbiased (with
// visibility) at 256 x 256, where the spot cone is 66 px in radius and the 32 px spatial disk of
// a pixel near its edge reaches well outside. Both are noise-free here (one delta light, see
// DirectAnalytic). Spot scenes: a neighbour outside the cone has pHat = 0 for the light, so
// pairwise MIS gives it no weight and biased mode must keep the energy (within 3 %; with the
// 1/M weights before pairwise MIS it was 0.41 x at 64 x 64). Biased <= unbiased per pixel (1e-4
// for rounding). Occlusion is where biased mode still loses energy: DirectShadowBias.
class DirectBias : public GpuTest, public ::testing::WithParamInterface<const char*> {};

constexpr uint32_t kBiasSize = 256;

TEST_P(DirectBias, BiasedKeepsTheEnergyOfTheSpotCone) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const std::string sceneName = GetParam();
  const scene::Scene s = loadAnalytic(dir, sceneName);
  const uint32_t W = kBiasSize, H = kBiasSize;
  const std::vector<AnalyticPixel> ex = analyticExpectation(s, W, H);
  ImageF biased, unbiased;
  renderStill(s, s.cameras[0], settingsFor(W, H, kRestirBiased, true), 0, 2,
              [&](const render::Renderer& r, uint32_t) { biased = r.readback(Aov::Direct); });
  renderStill(s, s.cameras[0], settingsFor(W, H, kRestirUnbiased, true), 0, 2,
              [&](const render::Renderer& r, uint32_t) { unbiased = r.readback(Aov::Direct); });
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x)
      ASSERT_LE(rgbMean(biased.at(x, y)), rgbMean(unbiased.at(x, y)) * (1 + 1e-4) + 1e-7) << x << "," << y;
  for (const Region& reg : {Region{"centre", 0.0, 0.75}, Region{"ring", 0.9, 1.3}, Region{"cone", 0.0, 1.557}}) {
    const double a = regionMeans(biased, ex, reg).first, b = regionMeans(unbiased, ex, reg).first;
    std::cout << fmt::format("[ {} ] biased / unbiased, {}: {:.4f} (energy loss {:.2f} %)\n", sceneName, reg.name,
                             a / b, 100 * (1 - a / b));
    RecordProperty(std::string("biased_over_unbiased_") + reg.name, fmt::format("{:.4f}", a / b));
    EXPECT_LE(a, b * (1 + 1e-4));
    EXPECT_GT(a, 0.97 * b) << reg.name;
  }
}

INSTANTIATE_TEST_SUITE_P(, DirectBias, ::testing::Values("SpotOverPlane", "SpotHardOverPlane"),
                         [](const auto& param) { return std::string(param.param); });

// ---- Many lights: convergence and error ordering ----------------------------------------------

constexpr uint32_t kRoomW = 64, kRoomH = 36;

// Per-pixel mean and variance of the mean of a mode's accumulated image.
struct Converged {
  ImageF mean;
  std::vector<double> varianceOfMean;  // 3 per pixel
  std::vector<double> sampleMeans;     // image mean of each independent frame or batch
  double imageMeanSe() const { return sampleSd(sampleMeans) / std::sqrt(double(sampleMeans.size())); }
};

// Independent frames (no history): N frames of one renderer; Var[mean] = s^2 / N.
Converged convergeIndependent(const scene::Scene& s, const ModeCase& m, uint32_t frames, uint32_t first,
                              uint32_t w = kRoomW, uint32_t h = kRoomH) {
  PixelStats st(w, h);
  Converged c;
  renderStill(s, s.cameras.at(0), settingsFor(w, h, m, false), first, frames,
              [&](const render::Renderer& r, uint32_t) {
                const ImageF img = r.readback(Aov::Direct);
                st.add(img);
                c.sampleMeans.push_back(imageMean(img));
              });
  c.mean = st.meanImage();
  c.varianceOfMean.resize(st.sum.size());
  for (size_t i = 0; i < st.sum.size(); ++i) c.varianceOfMean[i] = st.variance(i) / st.n;
  return c;
}

// Frames correlated through the temporal history: B batches of L frames, each batch a fresh
// Renderer, so the batch means are independent; Var[mean] = s^2(batch means) / B.
Converged convergeBatches(const scene::Scene& s, const ModeCase& m, uint32_t batches, uint32_t framesPerBatch,
                          uint32_t first) {
  PixelStats st(kRoomW, kRoomH);
  Converged c;
  for (uint32_t b = 0; b < batches; ++b) {
    PixelStats batch(kRoomW, kRoomH);
    renderStill(s, s.cameras.at(0), settingsFor(kRoomW, kRoomH, m, false), first + b * framesPerBatch, framesPerBatch,
                [&](const render::Renderer& r, uint32_t) { batch.add(r.readback(Aov::Direct)); });
    st.add(batch.means());
    c.sampleMeans.push_back(imageMean(batch.meanImage()));
  }
  c.mean = st.meanImage();
  c.varianceOfMean.resize(st.sum.size());
  for (size_t i = 0; i < st.sum.size(); ++i) c.varianceOfMean[i] = st.variance(i) / st.n;
  return c;
}

// Expected relMSE of two independent unbiased estimates a, b of the same image:
// E[(a - b)^2] = Var a + Var b per pixel and channel, divided by (ref^2 + eps) as compareImages does.
double expectedRelMse(const Converged& a, const Converged& b, double eps = kRelMseEpsilon) {
  double sum = 0.0;
  const size_t pixels = size_t(b.mean.width) * b.mean.height;
  for (size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) {
      const size_t i = p * 3 + size_t(c);
      const double ref = b.mean.rgba[p * 4 + size_t(c)];
      sum += (a.varianceOfMean[i] + b.varianceOfMean[i]) / (ref * ref + eps);
    }
  return sum / (double(pixels) * 3);
}

scene::Scene loadRoom(const std::filesystem::path& dir) {
  return scene::loadScene((dir / "AnalyticLightTests/ManyLightsRoom/ManyLightsRoom.gltf").string());
}

class DirectConvergence : public GpuTest {};

// ManyLightsRoom (512 emissive triangles, 64 point and 8 spot lights, occluders), full BRDF.
// Unbiased ReSTIR (spatiotemporal, 1/Z with visibility reuse) accumulated over B x L frames
// must converge to single-sample light sampling accumulated over N frames. Both are unbiased,
// so E[relMSE] ~= mean over pixel-channels of (Var[a] + Var[b]) / (ref^2 + eps), with Var[a]
// from the spread of B independent batch means (ReSTIR frames are correlated through the
// history; a fresh Renderer per batch makes batches independent) and Var[b] = s^2 / N (those
// frames are independent). A bias adds mean(bias^2 / (ref^2 + eps)) on top. The bound is 3x the
// expectation: relMSE is a mean over 6912 terms, so its own spread is a few percent, the
// variance estimates are noisy per pixel (7 degrees of freedom for ReSTIR) but unbiased and
// averaged over all pixels, and the division by the noisy reference inflates E[relMSE] above
// the estimate by about mean(3 Var[b] / ref^2) (second order), ~10 % here. 3x leaves room for
// these and still fails for a bias of ~15 % of the per-pixel noise everywhere.
//
// The reference is power-proportional light selection (one sample, f / p), not uniform: with
// light strengths spread over three decades, uniform selection needs ~13x the frames for the
// same variance (measured: relMSE 0.030 vs 0.0023 at 2048 frames), i.e. ~30,000 frames for a
// 0.25 % standard error of the image mean. Uniform selection is still checked: 256 frames
// must agree with the power reference within 4 combined standard errors.
TEST_F(DirectConvergence, UnbiasedRestirMatchesLightSamplingOnManyLightsRoom) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const scene::Scene s = loadRoom(dir);
  const Converged power = convergeIndependent(s, kPower, 1024, 100000);  // see the comment above
  const Converged restir = convergeBatches(s, kRestirUnbiased, 8, 16, 200000);
  const ImageError err = compareImages(restir.mean, power.mean);
  const double expected = expectedRelMse(restir, power);
  // Standard error of the ratio of image means, from the independent frames / batches (this
  // includes the correlation between pixels that spatial reuse creates).
  const double meanSe = std::hypot(power.imageMeanSe() / err.meanB, restir.imageMeanSe() / err.meanA);
  std::cout << fmt::format("ManyLightsRoom: mean restir {:.5f} (se {:.5f}) power {:.5f} (se {:.5f}) ratio {:.4f} "
                           "(se {:.4f}); relMSE {:.4g}, expected {:.4g}\n",
                           err.meanA, restir.imageMeanSe(), err.meanB, power.imageMeanSe(), err.meanA / err.meanB,
                           meanSe, err.relMse, expected);
  RecordProperty("mean_ratio_unbiased_over_power", fmt::format("{:.4f}", err.meanA / err.meanB));
  RecordProperty("relmse", fmt::format("{:.4g}", err.relMse));
  RecordProperty("expected_relmse", fmt::format("{:.4g}", expected));
  // Within 1 %, and within 4 standard errors. At the affordable frame counts the standard error
  // is ~0.6 % (measured 0.66 % with 1024 power frames and 8 x 16 ReSTIR frames), so 1 % is only
  // ~1.5 standard errors: the mean test alone resolves a bias of ~2.5 %; the relMSE test above
  // is the sensitive one (a per-pixel bias of a fraction of the noise shows there).
  EXPECT_NEAR(err.meanA / err.meanB, 1.0, 0.01);
  EXPECT_LT(std::abs(err.meanA / err.meanB - 1.0), 4 * meanSe);
  EXPECT_LT(err.relMse, 3.0 * expected);

  const Converged uniform = convergeIndependent(s, kUniform, 256, 300000);
  const double uMean = imageMean(uniform.mean), pMean = imageMean(power.mean);
  const double uSe = std::hypot(uniform.imageMeanSe(), power.imageMeanSe());
  std::cout << fmt::format("ManyLightsRoom: uniform {:.5f} power {:.5f} ratio {:.4f} (se {:.4f})\n", uMean, pMean,
                           uMean / pMean, uSe / pMean);
  EXPECT_LT(std::abs(uMean - pMean), 4 * uSe);

  // Biased 1/M reuse, same frames: its loss of energy, recorded.
  const Converged biased = convergeBatches(s, kRestirBiased, 8, 16, 200000);
  const double ratio = imageMean(biased.mean) / imageMean(restir.mean);
  std::cout << fmt::format("ManyLightsRoom: biased / unbiased image mean {:.4f}\n", ratio);
  RecordProperty("mean_ratio_biased_over_unbiased", fmt::format("{:.4f}", ratio));
  EXPECT_LT(ratio, 1.0);
  EXPECT_GT(ratio, 0.5);
}

class DirectLightTiles : public GpuTest {};

// Light presampling (restir_io.h) draws the candidates from per-frame tiles of independent
// source draws instead of from the source distribution itself; the marginal of each candidate
// is unchanged, so RIS with tiles must converge to RIS without them. ManyLightsRoom (584
// lights, so the default "auto" would not presample: forced on), 256 independent frames each:
// image means within 4 combined standard errors and relMSE within 3x its expectation from the
// per-pixel variances (as in DirectConvergence).
TEST_F(DirectLightTiles, PresampledRisMatchesRis) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const scene::Scene s = loadRoom(dir);
  const Converged plain = convergeIndependent(s, kRisNoTiles, 256, 600000);
  const Converged tiles = convergeIndependent(s, kRisTiles, 256, 700000);
  const ImageError err = compareImages(tiles.mean, plain.mean);
  const double expected = expectedRelMse(tiles, plain);
  const double se = std::hypot(tiles.imageMeanSe(), plain.imageMeanSe());
  std::cout << fmt::format("ManyLightsRoom: ris with tiles {:.5f}, without {:.5f} (se {:.5f}); relMSE {:.4g}, "
                           "expected {:.4g}\n",
                           err.meanA, err.meanB, se, err.relMse, expected);
  EXPECT_LT(std::abs(err.meanA - err.meanB), 4.0 * se);
  EXPECT_LT(err.relMse, 3.0 * expected);
}

class DirectOrdering : public GpuTest {};

// Error at equal frame count on ManyLightsRoom at 256 x 144 (584 lights: emissive triangles,
// points and spots; occluders; full BRDF). For each mode, K = 4 frames from a fresh renderer
// (frame indices 1000 r .. 1000 r + 3, the same for every mode; the single-sample modes and RIS
// render only the last), relMSE of the last frame against RIS accumulated over 64 independent
// frames, averaged over R = 2 repetitions. The reference's own noise adds its floor (printed,
// asserted below 10 % of the smallest error) to every mode alike. Uniform selection among
// lights whose strengths span three decades, power selection, RIS over 32 candidates, temporal
// reuse (4 frames: 4 x 32 candidates), then spatiotemporal reuse, biased (the default) and
// unbiased: each must be at least 10 % below the previous, in the mean and in every run.
// Measured (lavapipe): uniform ~50, power ~5, RIS 0.23, temporal 0.085, spatiotemporal 0.063.
//
// The spatial radius is the default, 4 px at 1920 px scaled to this image (4 x 256 / 1920 =
// 0.53 px, so the 2 px floor). The radius was 32 px at 1920 (4.3 px here) until the 1080p
// benchmark chose 4 px; an unscaled 32 px is 1/8 of this image, a
// good part of the room, and there the neighbours' lighting differs so much that spatial reuse
// does not beat temporal reuse on this scene at 4, 8 or 16 frames (measured with pairwise MIS
// and with the 1/M weights before it: docs/restir.md, "Measured").
TEST_F(DirectOrdering, ErrorDecreasesFromUniformToSpatiotemporalReuse) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const scene::Scene s = loadRoom(dir);
  const uint32_t W = 256, H = 144, K = 4, R = 2;
  const Converged ref = convergeIndependent(s, kRis, 64, 500000, W, H);
  const ModeCase kTemporalBiased{"RestirTemporalBiased", DirectMode::Restir, ReuseMode::Temporal, BiasMode::Biased, true};
  const ModeCase modes[] = {kUniform, kPower, kRis, kTemporalBiased, kRestirBiased, kRestirUnbiased};
  const size_t kTemporalIndex = 3;
  std::vector<double> means;
  std::vector<std::vector<double>> runs;
  for (const ModeCase& m : modes) {
    std::vector<double> errs;
    render::RendererSettings rs = settingsFor(W, H, m, false);
    EXPECT_FLOAT_EQ(rs.direct.spatialRadiusPixels(W),
                    std::max(passes::DirectLightingSettings::kMinAutoRadius, 4.0f * float(W) / 1920.0f));
    const bool history = m.mode == DirectMode::Restir;
    for (uint32_t rep = 0; rep < R; ++rep) {
      ImageF last;
      renderStill(s, s.cameras[0], rs, 1000 * rep + (history ? 0 : K - 1), history ? K : 1,
                  [&](const render::Renderer& r, uint32_t) { last = r.readback(Aov::Direct); });
      errs.push_back(compareImages(last, ref.mean).relMse);
    }
    means.push_back(meanOf(errs));
    std::cout << fmt::format("ManyLightsRoom {}x{}, frame {}: {:<30} relMSE {:.4g} (runs:", W, H, K, m.name,
                             means.back());
    for (double e : errs) std::cout << fmt::format(" {:.4g}", e);
    std::cout << ")\n";
    RecordProperty(std::string("relmse_") + m.name, fmt::format("{:.4g}", means.back()));
    runs.push_back(errs);
  }
  const double refFloor = expectedRelMse(ref, ref) / 2;
  std::cout << fmt::format("reference noise floor {:.3g}\n", refFloor);
  EXPECT_LT(refFloor, 0.1 * *std::min_element(means.begin(), means.end()));
  for (size_t i = 1; i < std::size(modes); ++i) {
    // Both spatiotemporal modes are compared with temporal reuse, not with each other.
    const size_t prev = i > kTemporalIndex ? kTemporalIndex : i - 1;
    EXPECT_LT(means[i], 0.9 * means[prev]) << modes[i].name << " vs " << modes[prev].name;
    for (uint32_t rep = 0; rep < R; ++rep) {
      EXPECT_LT(runs[i][rep], runs[prev][rep]) << modes[i].name << " vs " << modes[prev].name << ", run " << rep;
    }
  }
  RecordProperty("spatiotemporal_over_temporal", fmt::format("{:.3f}", means[4] / means[kTemporalIndex]));
}

class DirectSpatialReuse : public GpuTest {};

// Spatial reuse where it must help: EmissiveSquareOverPlane (one flat emitter over a flat
// ground, every pixel the same kind of surface), 64 x 64, lambertOnly, frame 4 of a still
// camera, relMSE against RIS accumulated over 128 frames (its own relMSE ~0.004 / 128 = 3e-5, a
// tenth of the smallest error measured), mean over R = 2 repetitions. With a
// 2 px radius the 5 neighbours' targets are nearly the pixel's own, so spatial reuse must cut
// the error (at least 10 %) both alone (vs RIS) and after temporal reuse (vs temporal). With
// the default 32 px radius on this 64 px image it does the opposite (measured: relMSE 5x that
// of RIS): recorded, not asserted, as the cost of 1/M and 1/Z weights with dissimilar
// neighbours (the generalised balance heuristic would bound it).
TEST_F(DirectSpatialReuse, SmallRadiusReducesErrorOnEmissiveSquare) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const scene::Scene s = loadAnalytic(dir, "EmissiveSquareOverPlane");
  const uint32_t W = 64, H = 64;
  PixelStats refStats(W, H);
  renderStill(s, s.cameras[0], settingsFor(W, H, kRis, true), 700000, 128,
              [&](const render::Renderer& r, uint32_t) { refStats.add(r.readback(Aov::Direct)); });
  const ImageF ref = refStats.meanImage();
  const ModeCase kSpatialBiased{"RestirSpatialBiased", DirectMode::Restir, ReuseMode::Spatial, BiasMode::Biased, true};
  const ModeCase kTemporalBiased{"RestirTemporalBiased", DirectMode::Restir, ReuseMode::Temporal, BiasMode::Biased, true};
  auto error = [&](const ModeCase& m, float radius) {
    render::RendererSettings rs = settingsFor(W, H, m, true);
    rs.direct.spatialRadius = radius;
    double sum = 0.0;
    for (uint32_t rep = 0; rep < 2; ++rep) {
      ImageF last;
      renderStill(s, s.cameras[0], rs, 1000 * rep, 4,
                  [&](const render::Renderer& r, uint32_t) { last = r.readback(Aov::Direct); });
      sum += compareImages(last, ref).relMse;
    }
    std::cout << fmt::format("EmissiveSquareOverPlane frame 4: {:<28} radius {:>2}: relMSE {:.4g}\n", m.name, radius,
                             sum / 2);
    return sum / 2;
  };
  const double ris = error(kRis, 2), spatial = error(kSpatialBiased, 2), temporal = error(kTemporalBiased, 2);
  const double spatiotemporal = error(kRestirBiased, 2), spatialWide = error(kSpatialBiased, 32);
  RecordProperty("spatial_r32_over_ris", fmt::format("{:.3f}", spatialWide / ris));
  EXPECT_LT(spatial, 0.9 * ris);
  EXPECT_LT(spatiotemporal, 0.9 * temporal);
}

// ---- Moving camera ------------------------------------------------------------------------------

class DirectMotion : public GpuTest, public ::testing::WithParamInterface<ModeCase> {};

// 64 frames along the orbit of builtin:default (with its orbiting sphere) at 48 x 32. Every
// frame: colour finite, reservoir W and M finite and >= 0. Every 16th frame: the image mean of
// the direct lighting against a still-camera reference at the same pose and animation time,
// rendered with the same mode (16 frames of a still camera, mean of the last 8, so the
// temporal history has converged as it would without motion). Within 10 %: the moving camera
// loses history at disocclusions and the screen edges (those pixels fall back to the
// initial reservoir, which is unbiased) and, in biased mode, reuses across slightly different
// surfaces; the run-to-run noise of one 48 x 32 frame mean is ~2-3 % here. A reprojection or
// weighting error that feeds on itself through the history is far outside. Biased mode: see
// below (it measured 0.87-1.08).
TEST_P(DirectMotion, OrbitStaysFiniteAndCloseToStillReference) {
  const ModeCase mode = GetParam();
  const scene::Scene s = scene::loadScene("builtin:default");
  const scene::Camera base = s.cameras.at(0);
  const scene::CameraPath path = scene::CameraPath::orbit(base, s.bounds());
  const uint32_t W = 48, H = 32, frames = 64;
  render::Renderer r(ctx(), s, settingsFor(W, H, mode, false));
  double worst = 0.0, ratioSum = 0.0;
  int checkpoints = 0;
  for (uint32_t f = 0; f < frames; ++f) {
    render::FrameInput in;
    in.camera = path.at(base, float(f));
    in.prevCamera = f > 0 ? path.at(base, float(f) - 1.0f) : in.camera;
    in.frame = float(f);
    in.frameIndex = f;
    r.render(in);
    const ImageF color = r.readback(Aov::Color);
    ASSERT_TRUE(allFinite(color)) << "frame " << f;
    for (Aov aov : {Aov::ReservoirW, Aov::ReservoirM}) {
      const ImageF v = r.readback(aov);
      for (size_t p = 0; p < size_t(W) * H; ++p)
        ASSERT_TRUE(std::isfinite(v.rgba[p * 4]) && v.rgba[p * 4] >= 0.0f) << "frame " << f << " pixel " << p;
    }
    if (f % 16 != 15) continue;
    const double moving = imageMean(r.readback(Aov::Direct));
    double reference = 0.0;
    renderStill(s, in.camera, settingsFor(W, H, mode, false), 10000 + 16 * f, 16,
                [&](const render::Renderer& still, uint32_t i) {
                  if (i >= 8) reference += imageMean(still.readback(Aov::Direct)) / 8;
                }, float(f));
    std::cout << fmt::format("{} frame {:2}: mean {:.5f} still reference {:.5f} ratio {:.4f}\n", mode.name, f, moving,
                             reference, moving / reference);
    worst = std::max(worst, std::abs(moving / reference - 1.0));
    ratioSum += moving / reference;
    ++checkpoints;
    if (mode.bias == BiasMode::Unbiased) {
      // One frame's mean: measured to swing by 8-12 % from frame to frame in both modes (e.g.
      // 1.08, 1.03, 0.97, 1.12 unbiased and 0.99, 1.08, 0.91, 1.00 biased), so a single frame
      // is held to 25 %, which still catches a runaway (the 1/Z temporal weights reached 3x
      // by frame 15 and 1e9 by frame 63); the mean over the 4 checkpoints to 10 % below.
      EXPECT_NEAR(moving / reference, 1.0, 0.25) << "frame " << f;
    } else {
      // Biased 1/M reuse loses more energy under motion (the history's pick, visible from last
      // frame's surface, is shaded with visibility from this one, and its M counts in full):
      // a measured property like its loss on the spot scenes, so only bounded for sanity.
      EXPECT_LT(moving / reference, 1.10) << "frame " << f;
      EXPECT_GT(moving / reference, 0.5) << "frame " << f;
    }
  }
  RecordProperty("worst_mean_deviation", fmt::format("{:.4f}", worst));
  if (mode.bias == BiasMode::Unbiased) {
    EXPECT_NEAR(ratioSum / checkpoints, 1.0, 0.10) << "mean over checkpoints";
  }
}

INSTANTIATE_TEST_SUITE_P(, DirectMotion, ::testing::Values(kRestirBiased, kRestirUnbiased),
                         [](const auto& param) { return std::string(param.param.name); });

// ---- AOVs -----------------------------------------------------------------------------------------

// A ground quad z = 0 (normal +Z), a point light at z = 2 and an occluding 1 x 1 quad at z = 1
// between them: the shadow on the ground is the square |x|, |y| < 1; the camera at z = 5 sees
// the occluder over |x|, |y| < 0.625 on the ground, so the ring between is visible shadow.
struct ShadowScene {
  TestScene t;
  scene::Camera cam = lookAt({0, 0, 5}, {0, 0, 0}, 2.0f * std::atan(0.5f));
  ShadowScene() {
    t.addQuad({0, 0, 0}, {50, 0, 0}, {0, -50, 0}, makeMaterial({1, 1, 1, 1}, 1.0f, 0.0f));
    t.addQuad({0, 0, 1}, {0.5f, 0, 0}, {0, -0.5f, 0}, makeMaterial({1, 1, 1, 1}, 1.0f, 0.0f));
    scene::PunctualLight l;
    l.type = scene::PunctualLight::Type::Point;
    l.position = {0, 0, 2};
    l.intensity = 10.0f;
    t.scene.punctualLights.push_back(l);
  }
  enum class Kind { Lit, Shadow, Occluder, Unsure };
  // Classifies the pixel centre; Unsure within 0.05 m (0.6 px) of any boundary.
  Kind classify(uint32_t x, uint32_t y, uint32_t w, uint32_t h) const {
    const DCamera dc(cam, w, h);
    const glm::dvec3 d = dc.ray({x + 0.5, y + 0.5}, {double(w), double(h)});
    glm::dvec3 top(0.0), ground(0.0);
    intersectPlane(dc.position, d, {0, 0, 1}, 1.0, top);
    intersectPlane(dc.position, d, {0, 0, 1}, 0.0, ground);
    const double m = 0.05;
    const double cTop = std::max(std::abs(top.x), std::abs(top.y));
    if (std::abs(cTop - 0.5) < m) return Kind::Unsure;
    if (cTop < 0.5) return Kind::Occluder;
    const double cGround = std::max(std::abs(ground.x), std::abs(ground.y));  // shadow: the occluder x 2
    if (std::abs(cGround - 1.0) < 2 * m) return Kind::Unsure;
    return cGround < 1.0 ? Kind::Shadow : Kind::Lit;
  }
};

// Biased mode's energy loss where occlusion differs between neighbours: ShadowScene at 256 x 256
// (one point light, so both modes are noise-free), biased against unbiased spatiotemporal reuse.
// A lit pixel near the shadow's edge has neighbours in the shadow; their unshadowed target for
// the light is as large as its own, so in biased mode pairwise MIS gives them their share of
// the weight, and they hold no sample (their pick is occluded, W = 0): the pixel darkens by
// about the share of its neighbours in the shadow. Unbiased mode traces V_i(y) for each
// neighbour and gives the shadowed ones no weight. Asserted: biased <= unbiased everywhere,
// equal (1e-3) on lit pixels farther than the spatial radius (plus 2 px) from the shadow, and
// the lit ground within that radius keeps more than half its energy; the loss is recorded.
class DirectShadowBias : public GpuTest {};

TEST_F(DirectShadowBias, BiasedLosesEnergyOnlyNearTheShadowEdge) {
  ShadowScene sc;
  const uint32_t W = kBiasSize, H = kBiasSize;
  ImageF biased, unbiased;
  // A fixed 32 px radius (RTXDI's 1080p radius, an eighth of this image) so the band near the
  // shadow holds enough pixels to measure; with the image-scaled radius (4.3 px here when the
  // default was 32 px at 1920) biased and unbiased agreed to 1e-4 on every lit pixel (440 within
  // the band).
  render::RendererSettings rsBiased = settingsFor(W, H, kRestirBiased, true);
  rsBiased.direct.spatialRadius = 32.0f;
  render::RendererSettings rsUnbiased = settingsFor(W, H, kRestirUnbiased, true);
  rsUnbiased.direct.spatialRadius = 32.0f;
  renderStill(sc.t.scene, sc.cam, rsBiased, 0, 2,
              [&](const render::Renderer& r, uint32_t) { biased = r.readback(Aov::Direct); });
  renderStill(sc.t.scene, sc.cam, rsUnbiased, 0, 2,
              [&](const render::Renderer& r, uint32_t) { unbiased = r.readback(Aov::Direct); });
  // Ground metres per pixel: the camera at z = 5 sees 5 m across the ground (tan(fov / 2) = 0.5).
  const double metresPerPixel = 5.0 / W;
  const double nearBand = (rsBiased.direct.spatialRadiusPixels(W) + 2.0) * metresPerPixel;
  const DCamera dc(sc.cam, W, H);
  double nearA = 0, nearB = 0, allA = 0, allB = 0;
  size_t nearCount = 0, farCount = 0;
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      const double a = rgbMean(biased.at(x, y)), b = rgbMean(unbiased.at(x, y));
      ASSERT_LE(a, b * (1 + 1e-4) + 1e-7) << x << "," << y;
      if (sc.classify(x, y, W, H) != ShadowScene::Kind::Lit) continue;
      glm::dvec3 ground(0.0);
      intersectPlane(dc.position, dc.ray({x + 0.5, y + 0.5}, {double(W), double(H)}), {0, 0, 1}, 0.0, ground);
      // Distance from the shadow square |x|, |y| < 1 on the ground.
      const double dx = std::max(0.0, std::abs(ground.x) - 1.0), dy = std::max(0.0, std::abs(ground.y) - 1.0);
      allA += a;
      allB += b;
      if (std::hypot(dx, dy) > nearBand) {
        ASSERT_NEAR(a, b, 1e-3 * b + 1e-7) << x << "," << y << ": far from the shadow, biased must be exact";
        ++farCount;
      } else {
        nearA += a;
        nearB += b;
        ++nearCount;
      }
    }
  std::cout << fmt::format("ShadowScene {} x {}: biased / unbiased, lit pixels within {:.2f} m of the shadow: {:.4f} "
                           "({} pixels); all lit pixels: {:.4f}\n",
                           W, H, nearBand, nearA / nearB, nearCount, allA / allB);
  RecordProperty("biased_over_unbiased_near_shadow", fmt::format("{:.4f}", nearA / nearB));
  RecordProperty("biased_over_unbiased_lit", fmt::format("{:.4f}", allA / allB));
  EXPECT_GT(farCount, 1000u);
  EXPECT_GT(nearCount, 1000u);
  EXPECT_GT(nearA, 0.5 * nearB);
}

class DirectAov : public GpuTest, public ::testing::WithParamInterface<ModeCase> {};

// shadowed = 1 in the occluder's shadow and 0 where lit; M = candidates in ris mode (and restir
// without reuse); W > 0 on lit pixels; with visibility reuse and no reuse W = 0 in the shadow.
// After spatial or temporal reuse with visibility reuse, a pixel deep in the shadow whose
// inputs all hold occluded picks (W = 0, never streamed) ends with an empty reservoir: the
// shade stage then has no sample to trace and writes shadowed = 0. This test accepts that
// (shadowed = 1, or an empty reservoir with zero direct light); DirectAov.ShadowedIsOneInUmbra
// asserts the stricter meaning the AOV's name promises.
TEST_P(DirectAov, ShadowedAndReservoirAovs) {
  const ModeCase m = GetParam();
  ShadowScene sc;
  const uint32_t W = 64, H = 64;
  render::RendererSettings rs = settingsFor(W, H, m, true);
  rs.direct.candidates = 7;
  ImageF shadowed, M, Wimg, direct;
  renderStill(sc.t.scene, sc.cam, rs, 0, 2, [&](const render::Renderer& r, uint32_t) {
    shadowed = r.readback(Aov::Shadowed);
    M = r.readback(Aov::ReservoirM);
    Wimg = r.readback(Aov::ReservoirW);
    direct = r.readback(Aov::Direct);
  });
  const bool reuse = m.mode == DirectMode::Restir && m.reuse != ReuseMode::None;
  size_t counts[4] = {0, 0, 0, 0}, emptyInShadow = 0;
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      const auto kind = sc.classify(x, y, W, H);
      ++counts[int(kind)];
      const float sh = shadowed.at(x, y)[0], mv = M.at(x, y)[0], wv = Wimg.at(x, y)[0];
      if (kind == ShadowScene::Kind::Unsure) continue;
      if (kind == ShadowScene::Kind::Shadow) {
        ASSERT_EQ(direct.at(x, y)[0], 0.0f) << x << "," << y;
        if (reuse && sh == 0.0f) {
          ASSERT_EQ(wv, 0.0f) << x << "," << y;
          ++emptyInShadow;
        } else {
          ASSERT_EQ(sh, 1.0f) << x << "," << y;
        }
        if (m.mode == DirectMode::Restir && m.visibilityReuse && m.reuse == ReuseMode::None) {
          ASSERT_EQ(wv, 0.0f) << x << "," << y;
        }
      } else {
        ASSERT_EQ(sh, 0.0f) << x << "," << y;
        ASSERT_GT(wv, 0.0f) << x << "," << y;
      }
      if (m.mode == DirectMode::Ris || (m.mode == DirectMode::Restir && m.reuse == ReuseMode::None)) {
        ASSERT_EQ(mv, 7.0f) << x << "," << y;
      }
    }
  RecordProperty("shadow_pixels_with_empty_reservoir", std::to_string(emptyInShadow));
  EXPECT_GT(counts[int(ShadowScene::Kind::Shadow)], 100u);
  EXPECT_GT(counts[int(ShadowScene::Kind::Lit)], 1000u);
}

// The shadowed AOV is documented as "white where the pixel's chosen light sample is occluded"
// and is the natural shadow mask: in the umbra it should be 1 whatever the reuse. With
// spatiotemporal reuse and visibility reuse it is 0 on the umbra pixels whose reservoir
// ended empty (see above). Fails until the shade stage reports those pixels as shadowed (e.g.
// debug.x = 1 when the reservoir holds M > 0 candidates but no sample survived visibility).
TEST_F(DirectAov, ShadowedIsOneInUmbra) {
  ShadowScene sc;
  const uint32_t W = 64, H = 64;
  ImageF shadowed;
  renderStill(sc.t.scene, sc.cam, settingsFor(W, H, kRestirBiased, true), 0, 2,
              [&](const render::Renderer& r, uint32_t) { shadowed = r.readback(Aov::Shadowed); });
  size_t wrong = 0, total = 0;
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      if (sc.classify(x, y, W, H) != ShadowScene::Kind::Shadow) continue;
      ++total;
      if (shadowed.at(x, y)[0] != 1.0f) ++wrong;
    }
  EXPECT_EQ(wrong, 0u) << "of " << total << " shadow pixels, " << wrong << " have shadowed != 1";
}

// The G-buffer stores depth, not position: shading points are rebuilt along the primary ray
// (shared/gbuffer_pack.h). An unoccluded plane far from the origin (coordinates near 1000),
// seen and lit at grazing angles (camera 3 degrees, point light 2 degrees above the plane), must
// show no self-shadowing: every shadow ray from a rebuilt point that the light reaches is
// unblocked, so the shadowed AOV is 0 on every pixel of the plane, on this frame and the next
// (which also reads last frame's rebuilt points in temporal reuse).
TEST(DirectSelfShadowing, PositionsFromDepthCastNoShadowOnAnOpenPlaneAtGrazingAngles) {
  TestScene t;
  const glm::vec3 centre(1000.0f, -800.0f, 0.0f);
  t.addQuad(centre, {400, 0, 0}, {0, -400, 0}, makeMaterial({0.5f, 0.5f, 0.5f, 1}, 1.0f, 0.0f));
  scene::PunctualLight l;
  l.type = scene::PunctualLight::Type::Point;
  l.position = centre + glm::vec3(-300.0f, 0.0f, 300.0f * std::tan(glm::radians(2.0f)));
  l.intensity = 1e5f;
  t.scene.punctualLights.push_back(l);
  const glm::vec3 eye = centre + glm::vec3(-200.0f, 0.0f, 200.0f * std::tan(glm::radians(3.0f)));
  const scene::Camera cam = lookAt(eye, centre + glm::vec3(100.0f, 0.0f, 0.0f), glm::radians(40.0f), {0, 0, 1});
  const uint32_t W = 96, H = 64;
  size_t plane = 0, shadowedPixels = 0;
  renderStill(t.scene, cam, settingsFor(W, H, kRestirBiased, true), 0, 2, [&](const render::Renderer& r, uint32_t) {
    const ImageF shadowed = r.readback(Aov::Shadowed);
    const ImageF position = r.readbackTarget(render::GBufferTarget::Position);
    for (uint32_t y = 0; y < H; ++y) {
      for (uint32_t x = 0; x < W; ++x) {
        if (position.at(x, y)[3] <= 0.0f) continue;
        ++plane;
        if (shadowed.at(x, y)[0] != 0.0f) ++shadowedPixels;
      }
    }
  });
  EXPECT_GT(plane, size_t(W * H) / 2);  // over both frames: the plane fills the lower half of the image
  EXPECT_EQ(shadowedPixels, 0u) << "of " << plane << " plane pixels";
}

const ModeCase kRestirNoReuse{"RestirNoReuse", DirectMode::Restir, ReuseMode::None, BiasMode::Biased, true};
INSTANTIATE_TEST_SUITE_P(, DirectAov, ::testing::Values(kRis, kRestirNoReuse, kRestirBiased, kRestirUnbiased),
                         [](const auto& param) { return std::string(param.param.name); });

// Temporal reuse caps the history at temporalCap x the current M, so M <= (1 + cap) M_initial,
// reached after cap + 1 frames of a still camera: M grows by M_initial per frame (8, 16, ...)
// until 5 x 8 = 40 with cap 4.
TEST_F(DirectAov, TemporalCapBoundsReservoirM) {
  ShadowScene sc;
  const uint32_t W = 32, H = 32;
  render::RendererSettings rs = settingsFor(W, H, kRestirTemporalUnbiased, true);
  rs.direct.bias = BiasMode::Biased;
  rs.direct.candidates = 8;
  rs.direct.temporalCap = 4.0f;
  std::vector<float> maxM;
  renderStill(sc.t.scene, sc.cam, rs, 0, 12, [&](const render::Renderer& r, uint32_t f) {
    const ImageF M = r.readback(Aov::ReservoirM);
    float mx = 0.0f;
    for (uint32_t y = 0; y < H; ++y)
      for (uint32_t x = 0; x < W; ++x) {
        const float v = M.at(x, y)[0];
        mx = std::max(mx, v);
        ASSERT_LE(v, (1.0f + rs.direct.temporalCap) * 8.0f) << "frame " << f;
        if (f >= 4) {
          ASSERT_EQ(v, 40.0f) << x << "," << y << " frame " << f;
        }
      }
    maxM.push_back(mx);
  });
  EXPECT_EQ(maxM[0], 8.0f);
  EXPECT_EQ(maxM[1], 16.0f);
}

// Temporal reuse finds its history on an instance that moves along the view direction: the
// depth test compares last frame's depth with where the point was then (the instance's motion
// undone), so the floor approaching the camera at 12.5-20 % of its depth a frame keeps its
// history and M grows by the 8 candidates every frame (8, 16, 24, 32). Comparing with the
// current point's depth instead rejects every pixel (M stays 8).
TEST_F(DirectAov, TemporalReuseFollowsAnInstanceMovingAlongTheView) {
  ApproachingFloorScene sc;
  const uint32_t W = 32, H = 24;
  render::RendererSettings rs = settingsFor(W, H, kRestirTemporalUnbiased, true);
  rs.direct.bias = BiasMode::Biased;
  rs.direct.candidates = 8;
  rs.direct.temporalCap = 20.0f;
  render::Renderer r(gpuContext(), sc.t.scene, rs);
  for (uint32_t f = 0; f < 4; ++f) {
    r.render(stillInput(sc.camera, f, float(f)));
    const ImageF M = r.readback(Aov::ReservoirM);
    size_t exact = 0;
    for (uint32_t y = 0; y < H; ++y)
      for (uint32_t x = 0; x < W; ++x) exact += M.at(x, y)[0] == 8.0f * float(f + 1);
    EXPECT_EQ(exact, size_t(W) * H) << "frame " << f;
  }
}

// Temporal search (--temporal-search k): where the reprojected pixel fails the similarity tests,
// up to k other previous-frame pixels within 2 px are tried. builtin:many-lights (100k emitter
// triangles hovering over the floor) under the orbit: parallax through the emitters makes many
// reprojected pixels show another surface, so with the search more pixels find a history (mean
// M of frame 7 at least 10 % higher; measured 1.4 x). With a still camera every reprojected
// pixel passes at once, the search draws no random numbers, and the image is the same to the bit.
class DirectTemporalSearch : public GpuTest {};

TEST_F(DirectTemporalSearch, FindsMoreHistoryUnderMotionAndChangesNothingWhenStill) {
  const scene::Scene s = scene::loadScene("builtin:many-lights");
  const scene::Camera base = s.cameras.at(0);
  const scene::CameraPath path = scene::CameraPath::orbit(base, s.bounds());
  const uint32_t W = 64, H = 36, frames = 8;
  auto run = [&](uint32_t search, bool moving, ImageF& color) {
    render::RendererSettings rs = settingsFor(W, H, kRestirTemporalUnbiased, false);
    rs.direct.bias = BiasMode::Biased;
    rs.indirect.mode = passes::IndirectMode::Off;
    rs.direct.temporalSearch = search;
    render::Renderer r(ctx(), s, rs);
    for (uint32_t f = 0; f < frames; ++f) {
      render::FrameInput in;
      in.camera = moving ? path.at(base, float(f)) : base;
      in.prevCamera = moving && f > 0 ? path.at(base, float(f) - 1.0f) : in.camera;
      in.frameIndex = f;
      r.render(in);
    }
    color = r.readback(Aov::Color);
    EXPECT_TRUE(allFinite(color));
    return imageMean(r.readback(Aov::ReservoirM));
  };
  ImageF still0, still8, moving0, moving8;
  run(0, false, still0);
  run(8, false, still8);
  EXPECT_EQ(compareImages(still8, still0).rmse, 0.0) << "a still camera: the search never runs";
  const double m0 = run(0, true, moving0), m8 = run(8, true, moving8);
  std::printf("temporal search: mean M of the moving frame %.2f without, %.2f with 8 tries\n", m0, m8);
  EXPECT_GT(m8, 1.1 * m0);
}

}  // namespace
}  // namespace restir::test
