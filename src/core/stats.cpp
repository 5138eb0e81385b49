// Summary statistics of pass timings and the stats JSON file (see core/stats.h).
#include "core/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "core/safe_file.h"

namespace restir {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// NaN (an empty pass) becomes JSON null rather than an invalid number.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

double median(const std::vector<double>& samples) { return percentile(samples, 50.0); }

double mean(const std::vector<double>& samples) {
  if (samples.empty()) return kNaN;
  return std::accumulate(samples.begin(), samples.end(), 0.0) / double(samples.size());
}

double min(const std::vector<double>& samples) {
  return samples.empty() ? kNaN : *std::min_element(samples.begin(), samples.end());
}

double max(const std::vector<double>& samples) {
  return samples.empty() ? kNaN : *std::max_element(samples.begin(), samples.end());
}

double percentile(const std::vector<double>& samples, double p) {
  if (samples.empty()) return kNaN;
  std::vector<double> sorted = samples;
  std::sort(sorted.begin(), sorted.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * double(sorted.size() - 1);
  const size_t below = size_t(rank);
  const size_t above = std::min(below + 1, sorted.size() - 1);
  const double f = rank - double(below);
  return sorted[below] + (sorted[above] - sorted[below]) * f;
}

void writeStatsJson(const std::string& path, const nlohmann::json& meta,
                    const std::vector<PassTiming>& passes) {
  nlohmann::json passesJson = nlohmann::json::object();
  double totalMedian = 0.0;
  for (const PassTiming& pass : passes) {
    if (passesJson.contains(pass.name))
      throw Error(path + ": pass name '" + pass.name + "' appears twice");
    const double passMedian = median(pass.milliseconds);
    if (!pass.milliseconds.empty()) totalMedian += passMedian;
    passesJson[pass.name] = {
        {"median_ms", number(passMedian)},
        {"mean_ms", number(mean(pass.milliseconds))},
        {"min_ms", number(min(pass.milliseconds))},
        {"max_ms", number(max(pass.milliseconds))},
        {"p90_ms", number(percentile(pass.milliseconds, 90.0))},
        {"samples", pass.milliseconds.size()},
    };
  }
  const nlohmann::json root = {
      {"meta", meta}, {"passes", passesJson}, {"total_median_ms", totalMedian}};

  const std::string text = root.dump(2) + "\n";
  writeFileAtomic(path, text.data(), text.size());
}

}  // namespace restir
