// Statistics shared by the CPU and GPU tests.
#pragma once

#include <cmath>
#include <vector>

namespace restir::test {

// Upper-tail chi-squared critical value for k degrees of freedom at p = 1e-4, by the
// Wilson-Hilferty approximation k (1 - 2/(9k) + z sqrt(2/(9k)))^3 with z = 3.7190 (the standard
// normal quantile at 1 - 1e-4). Slightly above the exact value: k = 15 gives 44.59 against
// 44.26, k = 19 51.08 against 50.80, k = 49 94.77 against 94.60, k = 63 113.65 against 113.51.
inline double chiSquaredCritical1e4(int k) {
  const double z = 3.7190;
  const double c = 2.0 / (9.0 * k);
  const double t = 1.0 - c + z * std::sqrt(c);
  return k * t * t * t;
}

// Running mean and sample variance (Welford), for Monte Carlo means within k standard errors.
struct MeanVar {
  double n = 0, mean = 0, m2 = 0;
  void add(double x) {
    n += 1;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
  }
  double variance() const { return n > 1 ? m2 / (n - 1) : 0.0; }
  double standardError() const { return std::sqrt(variance() / n); }
};

// Mean and standard error of independent samples (at least two).
struct MeanSe {
  double mean = 0.0, se = 0.0;
};
inline MeanSe meanSe(const std::vector<double>& v) {
  MeanVar mv;
  for (double x : v) mv.add(x);
  return {mv.mean, mv.standardError()};
}

}  // namespace restir::test
