// SharedAlias.*: scene::buildAliasTable (Vose) and the shader-side aliasBucket / aliasResolve of
// shaders/shared/alias_table.h. The implied distribution of a table is checked exactly; the
// sampling code by a chi-squared test whose critical value is for p = 1e-4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "common/test_stats.h"
#include "scene/light_list.h"
#include "shared/alias_table.h"

namespace restir::scene {
namespace {

using restir::test::chiSquaredCritical1e4;

using shared::AliasEntry;
using shared::aliasResolve;
using shared::aliasResolvedPdf;

float uniform01(std::mt19937& gen) { return float(gen() >> 8) * (1.0f / 16777216.0f); }

struct Case {
  std::string name;
  std::vector<float> weights;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  std::mt19937 gen(31337);
  {
    Case c{"random with zeros", {}};
    for (int i = 0; i < 50; ++i) c.weights.push_back(i % 7 == 3 ? 0.0f : uniform01(gen) * 10.0f);
    out.push_back(c);
  }
  {
    Case c{"one huge weight", std::vector<float>(20, 1.0f)};
    for (int i = 0; i < 20; ++i) c.weights[size_t(i)] = 0.5f + uniform01(gen);
    c.weights[13] = 1e6f;
    c.weights[4] = 0.0f;
    out.push_back(c);
  }
  out.push_back({"single element", {3.5f}});
  out.push_back({"all equal", std::vector<float>(16, 2.0f)});
  out.push_back({"zero and negative among positives", {0.0f, 1.0f, -2.0f, 3.0f, 0.0f}});
  {
    Case c{"many, three orders of magnitude", {}};
    for (int i = 0; i < 1000; ++i) c.weights.push_back(std::pow(10.0f, 3.0f * uniform01(gen)));
    out.push_back(c);
  }
  return out;
}

double positiveSum(const std::vector<float>& w) {
  double s = 0;
  for (float x : w) s += x > 0.0f ? double(x) : 0.0;
  return s;
}

// P(i) = (threshold_i + sum over buckets j aliased to i of (1 - threshold_j)) / n: what
// aliasBucket + aliasResolve choose with exact uniform random numbers.
std::vector<double> impliedDistribution(const std::vector<AliasEntry>& table) {
  const size_t n = table.size();
  std::vector<double> p(n, 0.0);
  for (size_t j = 0; j < n; ++j) {
    const double t = std::min(1.0, std::max(0.0, double(table[j].threshold)));
    p[j] += t / double(n);
    p[table[j].alias] += (1.0 - t) / double(n);
  }
  return p;
}

TEST(SharedAlias, PdfIsWeightOverSum) {
  for (const Case& c : cases()) {
    const auto table = buildAliasTable(c.weights);
    ASSERT_EQ(table.size(), c.weights.size()) << c.name;
    const double sum = positiveSum(c.weights);
    for (size_t i = 0; i < table.size(); ++i) {
      const double expected = c.weights[i] > 0.0f ? c.weights[i] / sum : 0.0;
      EXPECT_NEAR(table[i].pdf, expected, 1e-6) << c.name << " item " << i;
      EXPECT_LT(table[i].alias, table.size()) << c.name;
      EXPECT_GE(table[i].threshold, 0.0f) << c.name;
      EXPECT_LE(table[i].threshold, 1.0f) << c.name;
    }
  }
}

// The pdf a draw reports from its one entry (aliasResolvedPdf, what ReSTIR's candidates divide
// by) is, bit for bit, the chosen item's own pdf, for both outcomes of every bucket.
TEST(SharedAlias, ResolvedPdfIsTheChosenItemsOwnPdf) {
  for (const Case& c : cases()) {
    const auto table = buildAliasTable(c.weights);
    for (uint32_t b = 0; b < table.size(); ++b) {
      EXPECT_EQ(table[b].aliasPdf, table[table[b].alias].pdf) << c.name << " bucket " << b;
      for (float u1 : {0.0f, std::nextafter(table[b].threshold, 0.0f), table[b].threshold, 0.5f, 0.99999994f}) {
        const uint32_t item = aliasResolve(b, table[b], u1);
        EXPECT_EQ(aliasResolvedPdf(table[b], u1), table[item].pdf) << c.name << " bucket " << b << " u1 " << u1;
      }
    }
  }
}

TEST(SharedAlias, ImpliedDistributionEqualsPdf) {
  for (const Case& c : cases()) {
    const auto table = buildAliasTable(c.weights);
    const auto p = impliedDistribution(table);
    const double sum = positiveSum(c.weights);
    double total = 0;
    for (size_t i = 0; i < table.size(); ++i) {
      total += p[i];
      EXPECT_NEAR(p[i], double(table[i].pdf), 1e-5) << c.name << " item " << i;
      if (!(c.weights[i] > 0.0f)) {
        EXPECT_EQ(p[i], 0.0) << c.name << ": item " << i << " with weight " << c.weights[i] << " can be drawn";
        EXPECT_EQ(table[i].threshold, 0.0f) << c.name;
        EXPECT_GT(c.weights[table[i].alias], 0.0f) << c.name << ": bucket " << i << " aliases a zero item";
      } else {
        EXPECT_NEAR(p[i], c.weights[i] / sum, 1e-5) << c.name << " item " << i;
      }
    }
    EXPECT_NEAR(total, 1.0, 1e-12) << c.name;
  }
}

TEST(SharedAlias, SamplingPassesChiSquaredAndNeverDrawsZeroWeights) {
  const int draws = 1000000;
  for (const Case& c : cases()) {
    if (c.weights.size() < 2) continue;
    const auto table = buildAliasTable(c.weights);
    const uint n = uint(table.size());
    std::vector<double> count(n, 0.0);
    std::mt19937 gen(777);
    for (int d = 0; d < draws; ++d) {
      const uint bucket = shared::aliasBucket(uniform01(gen), n);
      const uint item = shared::aliasResolve(bucket, table[bucket], uniform01(gen));
      ASSERT_LT(item, n);
      count[item] += 1;
    }
    const double sum = positiveSum(c.weights);
    // Pool items whose expected count is below 5 into one cell (the usual chi-squared rule).
    double chi2 = 0, pooledObs = 0, pooledExp = 0;
    int cells = 0;
    for (uint i = 0; i < n; ++i) {
      const double expected = c.weights[i] > 0.0f ? draws * c.weights[i] / sum : 0.0;
      if (expected == 0.0) {
        EXPECT_EQ(count[i], 0.0) << c.name << ": zero-weight item " << i << " drawn";
        continue;
      }
      if (expected < 5.0) {
        pooledObs += count[i];
        pooledExp += expected;
        continue;
      }
      chi2 += (count[i] - expected) * (count[i] - expected) / expected;
      ++cells;
    }
    if (pooledExp > 0) {
      chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
      ++cells;
    }
    ASSERT_GE(cells, 2) << c.name;
    EXPECT_LT(chi2, chiSquaredCritical1e4(cells - 1)) << c.name << " cells " << cells;
  }
}

TEST(SharedAlias, SingleElementAlwaysDrawn) {
  const auto table = buildAliasTable({3.5f});
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table[0].pdf, 1.0f);
  for (float u0 : {0.0f, 0.5f, 0.99999994f})
    for (float u1 : {0.0f, 0.5f, 0.99999994f}) EXPECT_EQ(shared::aliasResolve(shared::aliasBucket(u0, 1), table[0], u1), 0u);
}

TEST(SharedAlias, EmptyOrNonPositiveWeightsGiveEmptyTable) {
  EXPECT_TRUE(buildAliasTable({}).empty());
  EXPECT_TRUE(buildAliasTable({0.0f, 0.0f, 0.0f}).empty());
  EXPECT_TRUE(buildAliasTable({0.0f, -1.0f}).empty());
}

TEST(SharedAlias, BucketCoversUnitIntervalEvenly) {
  EXPECT_EQ(shared::aliasBucket(0.0f, 7), 0u);
  EXPECT_EQ(shared::aliasBucket(0.99999994f, 7), 6u);  // largest float below 1
  EXPECT_EQ(shared::aliasBucket(1.0f, 7), 6u);         // clamped
  EXPECT_EQ(shared::aliasBucket(3.0f / 7.0f + 1e-6f, 7), 3u);
}

}  // namespace
}  // namespace restir::scene
