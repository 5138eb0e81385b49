// SharedGi.*: the ReSTIR GI maths of shaders/shared/restir_gi.h on the CPU: the geometry term and
// the reconnection Jacobian (Ouyang 2021, eq. 11) against finite differences of the directions
// themselves, the shift's validity rules, the storage form, and the unbiasedness of GI reservoir
// reuse on a toy problem with a known integral (tolerances from the trial count: 5 standard
// errors of the sample mean).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "shared/resampling.h"
#include "shared/restir_gi.h"

namespace restir::shared {
namespace {

float uniform01(std::mt19937& gen) { return float(gen() >> 8) * (1.0f / 16777216.0f); }

glm::dvec3 toD(vec3 v) { return glm::dvec3(v.x, v.y, v.z); }

vec3 randomUnit(std::mt19937& gen) {
  for (;;) {
    vec3 v(2.0f * uniform01(gen) - 1.0f, 2.0f * uniform01(gen) - 1.0f, 2.0f * uniform01(gen) - 1.0f);
    const float l = length(v);
    if (l > 0.1f && l <= 1.0f) return v / l;
  }
}

// A point on the front side of the plane through xs with normal ns, 0.3 to 2.3 away, at least
// ~17 degrees above the plane.
vec3 randomFrontPoint(std::mt19937& gen, vec3 xs, vec3 ns) {
  for (;;) {
    const vec3 d = randomUnit(gen);
    if (dot(d, ns) < 0.3f) continue;
    return xs + d * (0.3f + 2.0f * uniform01(gen));
  }
}

// The solid angle per unit area at xs seen from `eye`, by central differences (double precision)
// of the unit direction eye -> xs + a t + b b over the sample's tangent plane: |w_a x w_b|, the
// area that the unit square (a, b) maps to on the sphere of directions.
double solidAnglePerAreaFd(glm::dvec3 eye, glm::dvec3 xs, glm::dvec3 t, glm::dvec3 b) {
  const double h = 1e-5;
  auto dir = [&](double a, double c) { return glm::normalize(xs + a * t + c * b - eye); };
  const glm::dvec3 wa = (dir(h, 0) - dir(-h, 0)) / (2.0 * h);
  const glm::dvec3 wb = (dir(0, h) - dir(0, -h)) / (2.0 * h);
  return glm::length(glm::cross(wa, wb));
}

void tangentFrame(glm::dvec3 n, glm::dvec3& t, glm::dvec3& b) {
  const glm::dvec3 a = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  t = glm::normalize(glm::cross(a, n));
  b = glm::cross(n, t);
}

TEST(SharedGi, GeometryTermIsSolidAnglePerAreaByFiniteDifferences) {
  std::mt19937 gen(11);
  for (int i = 0; i < 200; ++i) {
    const vec3 xs(uniform01(gen), uniform01(gen), uniform01(gen));
    const vec3 ns = randomUnit(gen);
    const vec3 eye = randomFrontPoint(gen, xs, ns);
    glm::dvec3 t, b;
    tangentFrame(toD(ns), t, b);
    const double fd = solidAnglePerAreaFd(toD(eye), toD(xs), t, b);
    EXPECT_NEAR(giGeometryTerm(eye, xs, ns), fd, 1e-4 * fd) << "case " << i;
  }
}

// |J_{q->r}| = d w_r / d w_q for the same patch at x_s: the ratio of the two solid angles per
// area by finite differences; and J_{q->r} J_{r->q} = 1.
TEST(SharedGi, JacobianMatchesFiniteDifferencesOfTheShift) {
  std::mt19937 gen(12);
  for (int i = 0; i < 200; ++i) {
    const vec3 xs(2.0f * uniform01(gen), uniform01(gen), -uniform01(gen));
    const vec3 ns = randomUnit(gen);
    const vec3 q = randomFrontPoint(gen, xs, ns);
    const vec3 r = randomFrontPoint(gen, xs, ns);
    glm::dvec3 t, b;
    tangentFrame(toD(ns), t, b);
    const double fd = solidAnglePerAreaFd(toD(r), toD(xs), t, b) / solidAnglePerAreaFd(toD(q), toD(xs), t, b);
    const float j = giJacobian(q, r, xs, ns);
    EXPECT_NEAR(j, fd, 2e-4 * fd) << "case " << i;
    EXPECT_NEAR(j * giJacobian(r, q, xs, ns), 1.0f, 1e-5f) << "case " << i;
  }
  // The shift is undefined from a receiver in x_s's plane.
  EXPECT_EQ(giJacobian(vec3(1, 0, 0), vec3(0, 0, 1), vec3(0.0f), vec3(0, 0, 1)), 0.0f);
}

TEST(SharedGi, ShiftValidityIsSymmetricAndRejectsShortGrazingAndBackFacingReconnections) {
  const vec3 xs(0.0f), ns(0, 0, 1);
  const float minDistance = 0.1f, minCosine = std::cos(glm::radians(80.0f)), maxJacobian = 10.0f;
  EXPECT_TRUE(giReconnectionValid(vec3(0, 0, 1), xs, ns, minDistance, minCosine));
  EXPECT_FALSE(giReconnectionValid(vec3(0, 0, 0.05f), xs, ns, minDistance, minCosine)) << "too short";
  EXPECT_FALSE(giReconnectionValid(vec3(1, 0, 0.1f), xs, ns, minDistance, minCosine)) << "grazing (84 degrees)";
  EXPECT_TRUE(giReconnectionValid(vec3(1, 0, 0.2f), xs, ns, minDistance, minCosine)) << "79 degrees";
  EXPECT_FALSE(giReconnectionValid(vec3(0, 0, -1), xs, ns, minDistance, minCosine)) << "behind x_s's surface";
  // |J| = (1/1) / (1/4^2)... a receiver 4x farther straight above: |J| = 1/16, beyond 1/10.
  EXPECT_FALSE(giShiftValid(vec3(0, 0, 1), vec3(0, 0, 4), xs, ns, minDistance, minCosine, maxJacobian));
  EXPECT_TRUE(giShiftValid(vec3(0, 0, 1), vec3(0, 0, 3), xs, ns, minDistance, minCosine, maxJacobian));
  std::mt19937 gen(13);
  int valid = 0, invalid = 0;
  for (int i = 0; i < 2000; ++i) {
    const vec3 a(4.0f * uniform01(gen) - 2.0f, 4.0f * uniform01(gen) - 2.0f, 2.0f * uniform01(gen) - 0.2f);
    const vec3 b(4.0f * uniform01(gen) - 2.0f, 4.0f * uniform01(gen) - 2.0f, 2.0f * uniform01(gen) - 0.2f);
    const bool ab = giShiftValid(a, b, xs, ns, minDistance, minCosine, maxJacobian);
    EXPECT_EQ(ab, giShiftValid(b, a, xs, ns, minDistance, minCosine, maxJacobian)) << "case " << i;
    (ab ? valid : invalid) += 1;
  }
  EXPECT_GT(valid, 100);
  EXPECT_GT(invalid, 100);
}

// The 32-byte storage form keeps a sample that went through it once bit for bit (what
// gi-finalize weighs is what later stages read), clamps radiance to the half range, and rejects
// non-finite or negative values on the way back.
TEST(SharedGi, StorageFormIs32BytesAndUnpackDropsNonFiniteReservoirs) {
  static_assert(sizeof(PackedGiReservoir) == 32);
  static_assert(offsetof(PackedGiReservoir, targetPdf) == 12 && offsetof(PackedGiReservoir, W) == 28);
  GiReservoir r = giInitialReservoir(vec3(1, 2, 3), vec3(0, 1, 0), vec3(0.5f, 1.0f, 2.0f), 0.25f, 2.0f);
  EXPECT_FLOAT_EQ(r.W, 0.5f);
  EXPECT_FLOAT_EQ(r.wSum, 0.125f);
  EXPECT_FLOAT_EQ(r.M, 1.0f);
  const GiReservoir back = giReservoirUnpack(giReservoirPack(r));
  EXPECT_EQ(back.position, r.position);
  EXPECT_EQ(back.normal, r.normal);
  EXPECT_EQ(back.radiance, r.radiance);
  EXPECT_EQ(back.targetPdf, r.targetPdf);
  EXPECT_EQ(back.M, r.M);
  EXPECT_EQ(back.W, r.W);
  // A rounded sample: an oblique normal, radiance of any magnitude, a fractional confidence.
  std::mt19937 gen(17);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    GiReservoir raw = r;
    raw.normal = normalize(vec3(u(gen), u(gen), u(gen) + 1e-3f));
    raw.radiance = vec3(std::ldexp(u(gen) + 1.0f, int(gen() % 40) - 20), 0.1f * (u(gen) + 1.0f), 3e5f);
    raw.M = float(gen() % 2048u) * 0.5f;
    const GiReservoir q = giReservoirUnpack(giReservoirPack(raw));
    ASSERT_TRUE(giReservoirHasSample(q)) << i;
    const GiReservoir b = giReservoirUnpack(giReservoirPack(q));
    ASSERT_EQ(b.normal, q.normal) << i;
    ASSERT_EQ(b.radiance, q.radiance) << i;
    ASSERT_EQ(b.M, q.M) << i;
    ASSERT_EQ(q.radiance.z, 65504.0f) << "radiance beyond the half range is clamped, not infinite";
    ASSERT_LE(std::abs(length(q.normal) - 1.0f), 1e-6f);
  }
  GiReservoir nan = r;
  nan.radiance.y = std::nanf("");
  EXPECT_FALSE(giReservoirHasSample(giReservoirUnpack(giReservoirPack(nan))));
  EXPECT_EQ(giReservoirUnpack(giReservoirPack(nan)).M, 0.0f);
  GiReservoir inf = r;
  inf.radiance.x = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(giReservoirHasSample(giReservoirUnpack(giReservoirPack(inf)))) << "an infinity is rejected, not clamped";
  PackedGiReservoir bad = giReservoirPack(r);
  bad = giReservoirPack(r);
  bad.W = -1.0f;
  EXPECT_FALSE(giReservoirValid(giReservoirUnpack(bad)));
  // No sample when the target or the source density is 0; the candidate still counts.
  const GiReservoir empty = giInitialReservoir(vec3(0.0f), vec3(0, 0, 1), vec3(1.0f), 0.0f, 1.0f);
  EXPECT_FALSE(giReservoirHasSample(empty));
  EXPECT_EQ(empty.M, 1.0f);
}

// gi-finalize's reservoir from gi-initial's raw sample: one candidate whose W is 1 / the
// source pdf and whose target is pHat of the sample as stored (the rounded normal and radiance,
// so a later stage that reads it back evaluates the same pHat); M = 1 and no sample where the
// first ray found nothing or the radiance is zero or not finite.
TEST(SharedGi, FinalizedRawSampleIsTheInitialReservoirOfItsStoredForm) {
  GiReceiver q;
  q.position = vec3(0.0f);
  q.geoNormal = vec3(0, 0, 1);
  q.viewDir = normalize(vec3(0.3f, 0.0f, 1.0f));
  q.shading.normal = normalize(vec3(0.1f, 0.0f, 1.0f));
  q.shading.baseColor = vec3(0.7f, 0.5f, 0.3f);
  q.shading.roughness = 0.4f;
  q.shading.metalness = 0.2f;
  auto raw = [](vec3 position, vec3 normal, vec3 radiance, float sourcePdf, float marker) {
    PackedGiReservoir p{};
    p.position = position;
    p.normal = gbufferPackUnitVector(normal);
    const uvec2 l = giPackRadianceM(radiance, 1.0f);
    p.radianceRG = l.x;
    p.radianceBM = l.y;
    p.W = sourcePdf;
    p.targetPdf = marker;
    return p;
  };
  const vec3 xs(0.4f, -0.2f, 1.5f), ns = normalize(vec3(0.2f, 0.1f, -1.0f)), L(0.123456f, 2.34567f, 1e-3f);
  const GiReservoir r = giFinalizeRaw(raw(xs, ns, L, 0.8f, kGiRawSample), q, kLobesAll);
  ASSERT_TRUE(giReservoirValid(r));
  EXPECT_EQ(r.M, 1.0f);
  EXPECT_FLOAT_EQ(r.W, 1.0f / 0.8f);
  EXPECT_EQ(r.position, xs);
  EXPECT_NE(r.radiance, L) << "the radiance is the stored half-float one";
  const GiReservoir stored = giReservoirUnpack(giReservoirPack(r));
  EXPECT_EQ(stored.radiance, r.radiance);
  EXPECT_EQ(stored.normal, r.normal);
  EXPECT_EQ(r.targetPdf, giTarget(q, stored, kLobesAll)) << "pHat of the stored sample";
  EXPECT_NEAR(r.targetPdf, luminance(giContribution(q, xs, ns, L, kLobesAll)), 1e-3f * r.targetPdf);
  EXPECT_FLOAT_EQ(r.wSum, r.targetPdf / 0.8f);
  for (const PackedGiReservoir& p :
       {raw(xs, ns, L, 0.8f, kGiRawNone), raw(xs, ns, vec3(0.0f), 0.8f, kGiRawSample),
        raw(xs, ns, vec3(1.0f, std::nanf(""), 1.0f), 0.8f, kGiRawSample),
        raw(xs, ns, L, 0.0f, kGiRawSample), raw(xs, -ns, L, 0.8f, kGiRawSample)}) {
    const GiReservoir e = giFinalizeRaw(p, q, kLobesAll);
    EXPECT_FALSE(giReservoirValid(e));
    EXPECT_EQ(e.M, 1.0f) << "the candidate counts";
  }
}

// ---- Unbiasedness on a toy problem ------------------------------------------------------------
//
// Lambertian receivers (albedo rho) on the plane z = 0, facing +z, under a square patch at
// z = H (|x|, |y| <= A, facing down) whose outgoing radiance varies over it: L(x, y) =
// (1 + 0.8 x, 1 + 0.5 y^2, 0.5 + x^2). The reflected radiance at receiver c is
//   I = integral over the patch of (rho / pi) cos(theta_c) L G_c dA = rho H^2 / pi integral L / d^4 dA.
// Each receiver draws one initial sample by cosine-weighted hemisphere sampling (GI's
// initial sampling: the first bounce's hit on the patch, pdf cos / pi); the canonical receiver
// then combines its own reservoir with the neighbours' through the reconnection shift, as
// gi_spatial.rgen does, and E[f cos L W] must equal I.

constexpr float kRho = 0.8f, kH = 1.0f, kA = 0.75f;

vec3 patchRadiance(float x, float y) { return vec3(1.0f + 0.8f * x, 1.0f + 0.5f * y * y, 0.5f + x * x); }

glm::dvec3 exactReflected(vec3 receiver) {
  const int n = 1000;
  const double cell = 2.0 * kA / n;
  glm::dvec3 sum(0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -kA + (i + 0.5) * cell, y = -kA + (j + 0.5) * cell;
      const double dx = x - receiver.x, dy = y - receiver.y;
      const double d2 = dx * dx + dy * dy + double(kH) * kH;
      const vec3 L = patchRadiance(float(x), float(y));
      sum += glm::dvec3(L.x, L.y, L.z) / (d2 * d2);
    }
  return sum * (cell * cell * double(kRho) * kH * kH / 3.14159265358979323846);
}

GiReceiver receiverAt(vec3 p) {
  GiReceiver q;
  q.position = p;
  q.geoNormal = vec3(0, 0, 1);
  q.viewDir = vec3(0, 0, 1);
  q.shading.normal = vec3(0, 0, 1);
  q.shading.baseColor = vec3(kRho);
  q.shading.roughness = 1.0f;
  q.shading.metalness = 0.0f;
  return q;
}

// One initial GI reservoir at receiver q: a cosine-weighted direction, its hit on the patch.
GiReservoir initialAt(GiReceiver q, std::mt19937& gen) {
  const float u1 = uniform01(gen), u2 = uniform01(gen);
  const float r = std::sqrt(u1), phi = kTwoPi * u2;
  const vec3 w(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1)));
  GiReservoir empty = giReservoirEmpty();
  empty.M = 1.0f;
  if (w.z <= 0.0f) return empty;
  const float t = (kH - q.position.z) / w.z;
  const vec3 hit = q.position + w * t;
  if (std::abs(hit.x) > kA || std::abs(hit.y) > kA) return empty;
  GiReservoir probe = giReservoirEmpty();
  probe.position = hit;
  probe.normal = vec3(0, 0, -1);
  probe.radiance = patchRadiance(hit.x, hit.y);
  return giInitialReservoir(probe.position, probe.normal, probe.radiance, giTarget(q, probe, kLobeDiffuse),
                            w.z * kInvPi);
}

struct ShiftRules {
  float minDistance = 0.01f;
  float minCosine = 0.7f;    // 46 degrees: the patch's far parts are rejected from some receivers
  float maxJacobian = 3.0f;
  bool useJacobian = true;   // false: the control that leaves |J| out
};

// gi_spatial.rgen's combination at receivers[0] of every receiver's reservoir (no occluders:
// visibility is 1); returns the shaded estimate f cos L W.
vec3 combineAtCanonical(const std::vector<GiReceiver>& receivers, const std::vector<GiReservoir>& in,
                        const ShiftRules& rules, std::mt19937& gen) {
  const GiReceiver& c = receivers[0];
  const GiReservoir& cur = in[0];
  float N = 0.0f;
  for (size_t j = 1; j < in.size(); ++j) N += in[j].M;
  const float curHere = cur.targetPdf * giGeometryTerm(c.position, cur.position, cur.normal);
  float mCanonical = pairwiseCanonicalStart(N);
  GiReservoir result = giReservoirEmpty();
  for (size_t j = 1; j < in.size(); ++j) {
    const GiReservoir& r = in[j];
    const GiReceiver& n = receivers[j];
    const bool shiftsIn = giReservoirHasSample(r) && giShiftValid(n.position, c.position, r.position, r.normal,
                                                                  rules.minDistance, rules.minCosine, rules.maxJacobian);
    const float here = shiftsIn ? giTarget(c, r, kLobeDiffuse) : 0.0f;
    float jacobian = shiftsIn ? giJacobian(n.position, c.position, r.position, r.normal) : 0.0f;
    if (!rules.useJacobian && shiftsIn) jacobian = 1.0f;
    const float there = r.targetPdf * giGeometryTerm(n.position, r.position, r.normal);
    const float hereArea = here * giGeometryTerm(c.position, r.position, r.normal);
    giStreamShifted(result, r, pairwiseNeighborWeight(r.M, N, there, cur.M, hereArea), here, jacobian,
                    uniform01(gen));
    float curThere = 0.0f;
    if (curHere > 0.0f && giShiftValid(c.position, n.position, cur.position, cur.normal, rules.minDistance,
                                       rules.minCosine, rules.maxJacobian)) {
      curThere = giTargetArea(n, cur, kLobeDiffuse);
    }
    mCanonical += pairwiseCanonicalTerm(r.M, N, curThere, cur.M, curHere);
  }
  giReservoirStream(result, cur, cur.targetPdf, mCanonical * cur.targetPdf * cur.W, uniform01(gen));
  result.M = cur.M + N;
  giReservoirFinalize(result, 1.0f);
  if (!giReservoirValid(result)) return vec3(0.0f);
  return giContribution(c, result.position, result.normal, result.radiance, kLobeDiffuse) * result.W;
}

struct Estimate {
  glm::dvec3 mean{0.0}, se{0.0};
  int shiftsRejected = 0;
};

Estimate runToy(const std::vector<vec3>& positions, const ShiftRules& rules, int trials, uint32_t seed) {
  std::vector<GiReceiver> receivers;
  for (vec3 p : positions) receivers.push_back(receiverAt(p));
  std::mt19937 gen(seed);
  glm::dvec3 sum(0.0), sum2(0.0);
  Estimate e;
  std::vector<GiReservoir> in(receivers.size());
  for (int t = 0; t < trials; ++t) {
    for (size_t j = 0; j < receivers.size(); ++j) in[j] = initialAt(receivers[j], gen);
    for (size_t j = 1; j < receivers.size(); ++j) {
      if (giReservoirHasSample(in[j]) &&
          !giShiftValid(receivers[j].position, receivers[0].position, in[j].position, in[j].normal, rules.minDistance,
                        rules.minCosine, rules.maxJacobian)) {
        ++e.shiftsRejected;
      }
    }
    const vec3 f = combineAtCanonical(receivers, in, rules, gen);
    const glm::dvec3 d(f.x, f.y, f.z);
    sum += d;
    sum2 += d * d;
  }
  e.mean = sum / double(trials);
  e.se = glm::sqrt(glm::max(sum2 / double(trials) - e.mean * e.mean, 0.0) / double(trials - 1));
  return e;
}

const std::vector<vec3> kReceivers = {vec3(0.1f, 0.0f, 0.0f), vec3(0.5f, 0.1f, 0.0f), vec3(-0.4f, 0.3f, 0.0f),
                                      vec3(0.2f, -0.6f, 0.0f)};

// Pairwise MIS of the canonical receiver against three neighbours, with shifts rejected by the
// rules (46 degrees, |J| in [1/3, 3]): every channel within 5 standard errors of the quadrature,
// the standard error below 1 % (so a 5 % error could not hide), and some shifts rejected.
// The boiling filter's weight of a GI reservoir is pHat(Y) W, which for a finalised stream is
// its weight sum (normaliser 1); 0 without a sample or with W = 0.
TEST(SharedGi, BoilingWeightIsTargetTimesContributionWeight) {
  GiReservoir r = giReservoirEmpty();
  EXPECT_EQ(giReservoirBoilingWeight(r), 0.0f);
  GiReservoir src = giReservoirEmpty();
  src.position = vec3(0.0f, 1.0f, 0.0f);
  src.radiance = vec3(2.0f);
  giReservoirStream(r, src, 4.0f, 6.0f, 0.0f);
  giReservoirStream(r, src, 4.0f, 3.0f, 0.99f);
  giReservoirFinalize(r, 1.0f);
  EXPECT_FLOAT_EQ(giReservoirBoilingWeight(r), 9.0f);
  r.W = 0.0f;
  EXPECT_EQ(giReservoirBoilingWeight(r), 0.0f);
}

TEST(SharedGi, PairwiseReuseOfGiReservoirsIsUnbiased) {
  const glm::dvec3 exact = exactReflected(kReceivers[0]);
  const Estimate e = runToy(kReceivers, ShiftRules{}, 400000, 21);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_NEAR(e.mean[ch], exact[ch], 5.0 * e.se[ch] + 1e-5 * exact[ch]) << "channel " << ch;
    EXPECT_LT(e.se[ch], 0.01 * exact[ch]) << "channel " << ch;
  }
  EXPECT_GT(e.shiftsRejected, 1000);
  std::cout << "toy pairwise: " << e.mean.x << " +- " << e.se.x << " (exact " << exact.x << "), rejected "
            << e.shiftsRejected << "\n";
}

// One neighbour: the two-input balance heuristic that gi_temporal.rgen uses (pairwise MIS with
// k = 1 is that heuristic), here with a receiver far enough that many shifts are rejected.
TEST(SharedGi, TwoInputBalanceHeuristicReuseIsUnbiased) {
  const std::vector<vec3> two = {vec3(0.0f, 0.0f, 0.0f), vec3(0.7f, 0.2f, 0.0f)};
  const glm::dvec3 exact = exactReflected(two[0]);
  const Estimate e = runToy(two, ShiftRules{}, 400000, 22);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_NEAR(e.mean[ch], exact[ch], 5.0 * e.se[ch] + 1e-5 * exact[ch]) << "channel " << ch;
    EXPECT_LT(e.se[ch], 0.01 * exact[ch]);
  }
  // The same inputs combined by balanceHeuristic2 as gi_temporal.rgen writes it give the same
  // weights as pairwise MIS with one neighbour, for any targets.
  for (float a : {0.0f, 0.3f, 2.0f})
    for (float b : {0.0f, 0.7f, 5.0f}) {
      EXPECT_FLOAT_EQ(pairwiseNeighborWeight(3.0f, 3.0f, a, 1.0f, b), balanceHeuristic2(3.0f, a, 1.0f, b));
      EXPECT_FLOAT_EQ(pairwiseCanonicalTerm(3.0f, 3.0f, a, 1.0f, b) + pairwiseCanonicalStart(3.0f),
                      balanceHeuristic2(1.0f, b, 3.0f, a));
    }
}

// The control: the same reuse without the Jacobian in the neighbours' weights is measurably
// wrong, so the tests above could fail if giJacobian were missing, inverted or wrong.
TEST(SharedGi, ReuseWithoutTheJacobianIsBiased) {
  const glm::dvec3 exact = exactReflected(kReceivers[0]);
  ShiftRules rules;
  rules.useJacobian = false;
  const Estimate e = runToy(kReceivers, rules, 400000, 24);
  EXPECT_GT(std::abs(e.mean.x - exact.x), 8.0 * e.se.x) << e.mean.x << " vs " << exact.x;
  std::cout << "toy without J: " << e.mean.x << " +- " << e.se.x << " (exact " << exact.x << ")\n";
}

}  // namespace
}  // namespace restir::shared
