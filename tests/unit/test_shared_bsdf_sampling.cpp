// SharedBsdfSampling.*: the path-continuation sampling of shaders/shared/bsdf_sampling.h.
// Chi-squared tests of every sampler against its own pdf (hemisphere binned in theta x phi,
// expected counts by quadrature of the pdf, bins below 5 expected pooled, critical value at
// p = 1e-4), E[weight] = the directional albedo by quadrature, lobe probabilities, MIS weights
// and Russian roulette (5 sigma tolerances from the trial count).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "common/test_stats.h"
#include "shared/bsdf_sampling.h"

namespace restir::shared {
namespace {

using restir::test::chiSquaredCritical1e4;

constexpr double kPiD = 3.14159265358979323846;

ShadingSurface surface(vec3 baseColor, float roughness, float metalness) {
  ShadingSurface s;
  s.normal = vec3(0.0f, 0.0f, 1.0f);
  s.baseColor = baseColor;
  s.roughness = roughness;
  s.metalness = metalness;
  return s;
}

vec3 viewAt(double thetaDegrees) {
  const double t = thetaDegrees * kPiD / 180.0;
  return vec3(float(std::sin(t)), 0.0f, float(std::cos(t)));
}

struct ChiSquared {
  double statistic = 0.0;
  int dof = 0;
  double critical = 0.0;
};

// Draws n directions, bins them on the upper hemisphere (kTheta x kPhi bins, theta uniform in
// [0, pi/2]) plus one bin for "no sample" (sampler returned nothing or a lower-hemisphere
// direction), and compares with expected counts: the pdf integrated over each bin by a
// kSub x kSub midpoint rule in (theta, phi) with the sin(theta) Jacobian; the "no sample" bin
// expects 1 - (integral over the hemisphere).
ChiSquared chiSquaredTest(const std::function<bool(vec3 u, vec3& dir)>& sample,
                          const std::function<double(vec3 dir)>& pdf, int n) {
  constexpr int kTheta = 24, kPhi = 48, kSub = 24;
  std::vector<double> observed(kTheta * kPhi + 1, 0.0), expected(kTheta * kPhi + 1, 0.0);
  std::mt19937 gen(20240611u);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    vec3 u(uni(gen), uni(gen), uni(gen));
    for (int c = 0; c < 3; ++c) u[c] = std::min(u[c], 0.99999994f);
    vec3 d;
    if (!sample(u, d) || d.z <= 0.0f) {
      observed.back() += 1.0;
      continue;
    }
    const double theta = std::acos(std::min(1.0, double(d.z)));
    double phi = std::atan2(double(d.y), double(d.x));
    if (phi < 0.0) phi += 2.0 * kPiD;
    const int ti = std::min(kTheta - 1, int(theta / (0.5 * kPiD) * kTheta));
    const int pi = std::min(kPhi - 1, int(phi / (2.0 * kPiD) * kPhi));
    observed[size_t(ti * kPhi + pi)] += 1.0;
  }
  const double dTheta = 0.5 * kPiD / kTheta, dPhi = 2.0 * kPiD / kPhi;
  double total = 0.0;
  for (int ti = 0; ti < kTheta; ++ti)
    for (int pi = 0; pi < kPhi; ++pi) {
      double integral = 0.0;
      for (int a = 0; a < kSub; ++a)
        for (int b = 0; b < kSub; ++b) {
          const double theta = (ti + (a + 0.5) / kSub) * dTheta;
          const double phi = (pi + (b + 0.5) / kSub) * dPhi;
          const vec3 d(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                       float(std::cos(theta)));
          integral += pdf(d) * std::sin(theta);
        }
      integral *= dTheta * dPhi / (kSub * kSub);
      expected[size_t(ti * kPhi + pi)] = integral * n;
      total += integral;
    }
  expected.back() = std::max(0.0, 1.0 - total) * n;

  // Pool the bins expecting fewer than 5 into one (pbrt's and Mitsuba's rule).
  ChiSquared r;
  double pooledObserved = 0.0, pooledExpected = 0.0;
  int bins = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (expected[i] < 5.0) {
      pooledObserved += observed[i];
      pooledExpected += expected[i];
      continue;
    }
    r.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++bins;
  }
  if (pooledExpected >= 5.0) {
    r.statistic += (pooledObserved - pooledExpected) * (pooledObserved - pooledExpected) / pooledExpected;
    ++bins;
  } else {
    // Observations where (almost) nothing is expected: a sampler putting mass outside its pdf.
    EXPECT_LT(pooledObserved, 5.0 + 5.0 * std::sqrt(5.0)) << "samples where the pdf is ~0";
  }
  r.dof = bins - 1;
  r.critical = chiSquaredCritical1e4(r.dof);
  return r;
}

constexpr int kChiSamples = 1000000;

TEST(SharedBsdfSampling, CosineHemispherePassesChiSquared) {
  const ChiSquared c = chiSquaredTest(
      [](vec3 u, vec3& d) {
        d = sampleCosineHemisphere(vec2(u.x, u.y));
        return true;
      },
      [](vec3 d) { return double(cosineHemispherePdf(d.z)); }, kChiSamples);
  EXPECT_LT(c.statistic, c.critical) << "dof " << c.dof;
}

// The specular sampler alone (lobes = specular: VNDF half vectors reflected about v) against
// ggxReflectionPdf, over roughness and view angle. Reflections below the horizon are the
// "no sample" bin, whose expectation is 1 - the pdf's integral over the hemisphere.
class GgxVndfChiSquared : public ::testing::TestWithParam<std::tuple<float, double>> {};

TEST_P(GgxVndfChiSquared, ReflectedDirectionsMatchPdf) {
  const float roughness = std::get<0>(GetParam());
  const double viewDegrees = std::get<1>(GetParam());
  const ShadingSurface s = surface(vec3(0.8f), roughness, 1.0f);
  const vec3 V = viewAt(viewDegrees);
  const ChiSquared c = chiSquaredTest(
      [&](vec3 u, vec3& d) {
        BsdfSample b = sampleBsdf(s, V, kLobeSpecular, u);
        d = b.wi;
        return b.pdf > 0.0f;
      },
      [&](vec3 d) { return double(bsdfPdf(s, V, d, kLobeSpecular)); }, kChiSamples);
  EXPECT_LT(c.statistic, c.critical) << "roughness " << roughness << " view " << viewDegrees << " dof " << c.dof;
}

INSTANTIATE_TEST_SUITE_P(RoughnessAndViewAngle, GgxVndfChiSquared,
                         ::testing::Combine(::testing::Values(0.3f, 0.5f, 0.8f, 1.0f),
                                            ::testing::Values(0.0, 45.0, 80.0)),
                         [](const auto& p) {
                           return "Roughness" + std::to_string(int(std::get<0>(p.param) * 100)) + "View" +
                                  std::to_string(int(std::get<1>(p.param)));
                         });

// The full mixture (Fresnel-weighted lobe choice) against bsdfPdf: dielectric and half metal.
TEST(SharedBsdfSampling, MixtureOfLobesPassesChiSquared) {
  for (float metal : {0.0f, 0.5f}) {
    for (double view : {10.0, 60.0}) {
      const ShadingSurface s = surface(vec3(0.6f, 0.4f, 0.2f), 0.4f, metal);
      const vec3 V = viewAt(view);
      const ChiSquared c = chiSquaredTest(
          [&](vec3 u, vec3& d) {
            BsdfSample b = sampleBsdf(s, V, kLobesAll, u);
            d = b.wi;
            return b.pdf > 0.0f;
          },
          [&](vec3 d) { return double(bsdfPdf(s, V, d, kLobesAll)); }, kChiSamples);
      EXPECT_LT(c.statistic, c.critical) << "metalness " << metal << " view " << view << " dof " << c.dof;
    }
  }
}

// The VNDF integrates to 1 over half vectors (Heitz 2018, eq. 2): quadrature over the hemisphere.
TEST(SharedBsdfSampling, VisibleNormalDensityIntegratesToOne) {
  for (float alpha : {0.1f, 0.5f, 1.0f}) {
    for (double view : {0.0, 60.0, 85.0}) {
      const vec3 V = viewAt(view);
      const int nt = 800, np = 400;
      double sum = 0.0;
      for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
          const double theta = (i + 0.5) / nt * 0.5 * kPiD, phi = (j + 0.5) / np * 2.0 * kPiD;
          const vec3 h(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                       float(std::cos(theta)));
          sum += ggxVndfPdf(V.z, h.z, dot(V, h), alpha) * std::sin(theta);
        }
      sum *= (0.5 * kPiD / nt) * (2.0 * kPiD / np);
      EXPECT_NEAR(sum, 1.0, 2e-3) << "alpha " << alpha << " view " << view;
    }
  }
}

// E[weight] = integral of f cos over the hemisphere (the directional albedo, by quadrature),
// per channel, within 5 standard errors of the sample mean.
TEST(SharedBsdfSampling, MeanWeightEqualsDirectionalAlbedo) {
  std::mt19937 gen(7u);
  std::uniform_real_distribution<float> uni(0.0f, 0.99999994f);
  for (float roughness : {0.3f, 1.0f}) {
    for (float metal : {0.0f, 1.0f}) {
      for (double view : {0.0, 70.0}) {
        const ShadingSurface s = surface(vec3(0.9f, 0.5f, 0.1f), roughness, metal);
        const vec3 V = viewAt(view);
        const int nt = 1000, np = 200;
        glm::dvec3 albedo(0.0);
        for (int i = 0; i < nt; ++i)
          for (int j = 0; j < np; ++j) {
            const double theta = (i + 0.5) / nt * 0.5 * kPiD, phi = (j + 0.5) / np * 2.0 * kPiD;
            const vec3 L(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                         float(std::cos(theta)));
            albedo += glm::dvec3(evalBrdf(s, V, L, kLobesAll)) * (double(L.z) * std::sin(theta));
          }
        albedo *= (0.5 * kPiD / nt) * (2.0 * kPiD / np);
        const int n = 400000;
        glm::dvec3 sum(0.0), sum2(0.0);
        for (int k = 0; k < n; ++k) {
          BsdfSample b = sampleBsdf(s, V, kLobesAll, vec3(uni(gen), uni(gen), uni(gen)));
          const glm::dvec3 w(b.weight);
          sum += w;
          sum2 += w * w;
        }
        for (int c = 0; c < 3; ++c) {
          const double mean = sum[c] / n, var = sum2[c] / n - mean * mean;
          EXPECT_NEAR(mean, albedo[c], 5.0 * std::sqrt(var / n) + 1e-3 * albedo[c])
              << "roughness " << roughness << " metal " << metal << " view " << view << " channel " << c;
        }
      }
    }
  }
}

TEST(SharedBsdfSampling, LambertOnlyWeightIsTheBaseColour) {
  const ShadingSurface s = surface(vec3(0.7f, 0.5f, 0.25f), 0.5f, 0.0f);
  std::mt19937 gen(3u);
  std::uniform_real_distribution<float> uni(0.0f, 0.99999994f);
  for (int k = 0; k < 1000; ++k) {
    BsdfSample b = sampleBsdf(s, viewAt(30.0), kLobeDiffuse, vec3(uni(gen), uni(gen), uni(gen)));
    if (b.pdf <= 0.0f) continue;  // u.y so close to 1 that the direction is on the horizon
    EXPECT_NEAR(b.weight.x, 0.7f, 1e-5f);
    EXPECT_NEAR(b.weight.y, 0.5f, 1e-5f);
    EXPECT_NEAR(b.weight.z, 0.25f, 1e-5f);
  }
}

TEST(SharedBsdfSampling, LobeProbabilitiesSumToOneAndRespectTheLobeMask) {
  std::mt19937 gen(11u);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (int k = 0; k < 10000; ++k) {
    const ShadingSurface s = surface(vec3(uni(gen), uni(gen), uni(gen)), uni(gen), uni(gen) < 0.2f ? 1.0f : uni(gen));
    const float NdotV = uni(gen);
    const LobeProbabilities all = lobeProbabilities(s, NdotV, kLobesAll);
    EXPECT_NEAR(all.diffuse + all.specular, 1.0f, 1e-6f);
    EXPECT_GE(all.diffuse, 0.0f);
    EXPECT_GT(all.specular, 0.0f);  // F0 >= 0.04 for dielectrics: the specular lobe is always reachable
    const LobeProbabilities d = lobeProbabilities(s, NdotV, kLobeDiffuse);
    EXPECT_EQ(d.diffuse, 1.0f);
    EXPECT_EQ(d.specular, 0.0f);
    const LobeProbabilities sp = lobeProbabilities(s, NdotV, kLobeSpecular);
    EXPECT_EQ(sp.specular, 1.0f);
    EXPECT_EQ(sp.diffuse, 0.0f);
  }
  // A pure metal has no diffuse lobe: never choose it.
  EXPECT_EQ(lobeProbabilities(surface(vec3(0.9f), 0.5f, 1.0f), 0.5f, kLobesAll).diffuse, 0.0f);
}

TEST(SharedBsdfSampling, MisWeightsOfTwoStrategiesSumToOne) {
  std::mt19937 gen(5u);
  std::uniform_real_distribution<float> uni(-20.0f, 20.0f);
  for (int k = 0; k < 10000; ++k) {
    const float a = std::exp(uni(gen)), b = std::exp(uni(gen));  // densities from 2e-9 to 5e8
    EXPECT_NEAR(powerHeuristic(a, b) + powerHeuristic(b, a), 1.0f, 1e-5f) << a << " " << b;
    EXPECT_NEAR(balanceHeuristic(a, b) + balanceHeuristic(b, a), 1.0f, 1e-5f) << a << " " << b;
  }
  EXPECT_EQ(powerHeuristic(1e30f, 1e30f), 0.5f);  // no overflow to inf / inf
  EXPECT_EQ(powerHeuristic(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(powerHeuristic(3.0f, 0.0f), 1.0f);
}

// Roulette with survival q and survivors divided by q: the estimator Y = [u < q] / q has mean 1
// and variance (1 - q) / q; n trials, 5 sigma.
TEST(SharedBsdfSampling, RussianRouletteLeavesTheMeanUnchanged) {
  std::mt19937 gen(13u);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (vec3 t : {vec3(0.9f, 0.5f, 0.2f), vec3(0.3f, 0.1f, 0.05f), vec3(0.01f), vec3(2.0f, 0.0f, 0.0f)}) {
    const float q = russianRouletteSurvival(t);
    EXPECT_GE(q, kMinSurvival);
    EXPECT_LE(q, 1.0f);
    const int n = 1000000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += uni(gen) < q ? 1.0 / q : 0.0;
    const double sigma = std::sqrt((1.0 - q) / q / n);
    EXPECT_NEAR(sum / n, 1.0, 5.0 * sigma + 1e-9) << "q " << q;
  }
}

}  // namespace
}  // namespace restir::shared
