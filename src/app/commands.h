// The subcommands of the restir executable (options in app/options.h).
#pragma once

#include <string>

#include "app/options.h"

namespace restir::app {

int runRender(const RenderCommandOptions& options);
// `restir bench`: renders `warmup` frames unmeasured, then `frames` measured frames, and writes
// per-pass GPU-time statistics (median, mean, min, max, p90) and the settings as JSON.
int runBench(const BenchCommandOptions& options);
int runView(const ViewCommandOptions& options);
int runDevices();
int runCompare(const std::string& test, const std::string& reference, const std::string& heatmap);

}  // namespace restir::app
