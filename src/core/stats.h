// GPU pass timings across frames and their summary statistics, written as JSON by the
// benchmarks and `restir render --stats`.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace restir {

// One pass's GPU time in each measured frame.
struct PassTiming {
  std::string name;                  // pass name, the key in the stats JSON
  std::vector<double> milliseconds;  // one entry per frame (ms)
};

// Summary statistics of a sample; each returns NaN for an empty sample.
double median(const std::vector<double>& samples);
double mean(const std::vector<double>& samples);
double min(const std::vector<double>& samples);
double max(const std::vector<double>& samples);
// p in [0,100], linear interpolation between closest ranks (numpy's default): rank p/100 (n-1).
double percentile(const std::vector<double>& samples, double p);

// Writes {"meta": meta, "passes": {"<name>": {"median_ms", "mean_ms", "min_ms", "max_ms",
// "p90_ms", "samples"}}, "total_median_ms": sum of the passes' medians}. An empty pass has
// null statistics, samples 0, and adds nothing to the total. Creates parent directories; the
// file is replaced atomically (core/safe_file.h), so a failed write leaves no partial file.
// Throws restir::Error naming the file when it cannot be written or a pass name repeats.
void writeStatsJson(const std::string& path, const nlohmann::json& meta,
                    const std::vector<PassTiming>& passes);

}  // namespace restir
