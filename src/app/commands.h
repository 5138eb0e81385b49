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
// `restir compare`: prints relMSE, RMSE, PSNR, the means and the worst-pixel statistics
// (core/metrics.h); optionally writes the heat map (PNG) and the numbers as JSON. With
// `luminance`, both images are reduced to their luminance first (luminanceImage).
int runCompare(const std::string& test, const std::string& reference, const std::string& heatmap,
               const std::string& json, bool luminance = false);

}  // namespace restir::app
