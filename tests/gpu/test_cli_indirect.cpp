// The restir executable's path-tracing flags end to end: --mode reference is deterministic for a
// --seed (and differs for another), --bounces/--indirect reach the renderer, and
// `restir compare --heatmap` writes a heat map of the test image's size.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/run_command.h"
#include "core/image.h"
#include "core/metrics.h"

namespace restir::test {
namespace {


RunResult run(const std::string& args) { return runCommand(std::string(RESTIR_BINARY) + " " + args); }

std::filesystem::path tempDir() {
  auto dir = std::filesystem::temp_directory_path() / ("restir_cli_indirect_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(CliIndirect, ReferenceModeIsDeterministicForASeed) {
  const auto dir = tempDir();
  const std::string common = "render --scene builtin:default --width 24 --height 16 --mode reference --spp 4 --quiet";
  ASSERT_EQ(run(common + " --seed 3 --out " + (dir / "a.exr").string()).exitCode, 0);
  ASSERT_EQ(run(common + " --seed 3 --out " + (dir / "b.exr").string()).exitCode, 0);
  ASSERT_EQ(run(common + " --seed 4 --out " + (dir / "c.exr").string()).exitCode, 0);
  const ImageF a = readExr((dir / "a.exr").string()), b = readExr((dir / "b.exr").string()),
               c = readExr((dir / "c.exr").string());
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_NE(a.rgba, c.rgba);
  EXPECT_GT(compareImages(a, c).meanB, 0.0);
}

TEST(CliIndirect, BouncesAndIndirectFlagsChangeTheImage) {
  const auto dir = tempDir();
  const std::string common = "render --scene builtin:default --width 24 --height 16 --direct power --quiet";
  ASSERT_EQ(run(common + " --indirect off --aov indirect --out " + (dir / "off.exr").string()).exitCode, 0);
  ASSERT_EQ(run(common + " --bounces 4 --rr-start 3 --indirect-candidates 2 --clamp 10 --aov indirect --out " +
                (dir / "on.exr").string())
                .exitCode,
            0);
  const ImageF off = readExr((dir / "off.exr").string()), on = readExr((dir / "on.exr").string());
  double offSum = 0.0, onSum = 0.0;
  for (size_t p = 0; p < off.rgba.size(); p += 4) offSum += off.rgba[p], onSum += on.rgba[p];
  EXPECT_EQ(offSum, 0.0);
  EXPECT_GT(onSum, 0.0);
  EXPECT_NE(run(common + " --bounces 0 --out " + (dir / "x.png").string()).exitCode, 0);
  EXPECT_NE(run(common + " --mode nonsense --out " + (dir / "x.png").string()).exitCode, 0);
}

// The heat map: same size as the inputs; black (relMSE below 1e-4) for identical images, and
// brighter where one image was changed.
TEST(CliIndirect, CompareWritesAHeatmap) {
  const auto dir = tempDir();
  ImageF a(8, 4);
  for (float& v : a.rgba) v = 0.5f;
  ImageF b = a;
  for (int c = 0; c < 3; ++c) b.rgba[size_t(c)] = 2.0f;  // pixel (0, 0) changed
  writeExr((dir / "a.exr").string(), a);
  writeExr((dir / "b.exr").string(), b);
  const RunResult r = run("compare " + (dir / "b.exr").string() + " " + (dir / "a.exr").string() + " --heatmap " +
                          (dir / "heat.png").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("mean: "), std::string::npos) << r.output;
  const ImageF heat = readPng((dir / "heat.png").string());
  ASSERT_EQ(heat.width, 8u);
  ASSERT_EQ(heat.height, 4u);
  EXPECT_GT(heat.at(0, 0)[0] + heat.at(0, 0)[1], 0.5f);  // relMSE 9 / (0.25 + 0.01): the top of the ramp
  EXPECT_LT(heat.at(5, 2)[0] + heat.at(5, 2)[1] + heat.at(5, 2)[2], 0.01f);  // identical pixel: black
}

}  // namespace
}  // namespace restir::test
