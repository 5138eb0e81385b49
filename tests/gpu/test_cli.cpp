// The restir executable end to end: renders to valid PNG and EXR files, names its commit, and
// bad input gives one line naming the problem and a non-zero exit code.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "common/run_command.h"
#include "common/test_paths.h"
#include "core/image.h"

namespace restir::test {
namespace {


RunResult run(const std::string& args, const std::string& environment = "") {
  return runCommand(environment + " " + std::string(RESTIR_BINARY) + " " + args);
}

std::filesystem::path tempDir() {
  auto dir = std::filesystem::temp_directory_path() / ("restir_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}


TEST(Cli, RendersDefaultSceneToPngAndExr) {
  auto dir = tempDir();
  auto png = dir / "default.png", exr = dir / "default.exr";
  RunResult a = run("render --width 64 --height 48 --validate --quiet --out " + png.string());
  ASSERT_EQ(a.exitCode, 0) << a.output;
  RunResult b = run("render --width 64 --height 48 --validate --quiet --out " + exr.string());
  ASSERT_EQ(b.exitCode, 0) << b.output;
  ImageF p = readPng(png.string());
  ImageF e = readExr(exr.string());
  EXPECT_EQ(p.width, 64u);
  EXPECT_EQ(p.height, 48u);
  EXPECT_EQ(e.width, 64u);
  EXPECT_EQ(e.height, 48u);
  double sum = 0.0;
  for (float v : e.rgba) sum += v;
  EXPECT_GT(sum, 0.0) << "the default scene should not be black";
}

// `--version` names the commit the binary was built from (cmake/version.cmake: short hash,
// "-dirty" for uncommitted sources, "unknown" without git), and the bench JSON carries the same
// stamp, so every measurement names its binary.
TEST(Cli, VersionNamesTheCommitAndBenchJsonCarriesIt) {
  RunResult v = run("--version");
  ASSERT_EQ(v.exitCode, 0) << v.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_match(v.output, m, std::regex("restir (([0-9a-f]{7,}(-dirty)?)|unknown)\n"))) << v.output;
  const std::string commit = m[1];
  auto json = tempDir() / "version_bench.json";
  RunResult b = run("bench --width 16 --height 16 --frames 2 --warmup 0 --quiet --json " + json.string());
  ASSERT_EQ(b.exitCode, 0) << b.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["meta"]["commit"], commit);
}

TEST(Cli, EveryAovWrites) {
  auto dir = tempDir();
  for (const char* aov : {"position", "albedo", "normal", "geonormal", "roughness", "metalness", "depth", "motion"}) {
    auto out = dir / (std::string("aov_") + aov + ".png");
    RunResult r = run(std::string("render --width 32 --height 24 --quiet --aov ") + aov + " --out " + out.string());
    EXPECT_EQ(r.exitCode, 0) << aov << ": " << r.output;
    EXPECT_TRUE(std::filesystem::exists(out)) << aov;
  }
}

TEST(Cli, CompareIdenticalImages) {
  auto dir = tempDir();
  auto exr = dir / "cmp.exr";
  ASSERT_EQ(run("render --width 32 --height 24 --quiet --out " + exr.string()).exitCode, 0);
  RunResult r = run("compare " + exr.string() + " " + exr.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("relMSE: 0\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("RMSE: 0\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("PSNR: inf"), std::string::npos) << r.output;
}

// No Vulkan driver at all (the loader finds no ICD): one line, exit code 1, no crash.
TEST(Cli, NoVulkanDriverIsOneLine) {
  RunResult r = run("render --width 8 --height 8 --out /tmp/restir_nodriver.png",
                    "VK_DRIVER_FILES=/nonexistent/icd.json VK_ICD_FILENAMES=/nonexistent/icd.json");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("Vulkan"), std::string::npos) << r.output;
}

struct BadInput {
  const char* args;
  int exitCode;
  const char* mentions;
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, OneLineAndExitCode) {
  const BadInput& c = GetParam();
  RunResult r = run(c.args);
  EXPECT_EQ(r.exitCode, c.exitCode) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(c.mentions), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(BadInput{"render --no-such-flag", 2, "--no-such-flag"},
                      BadInput{"render --width 0", 2, "--width"},
                      BadInput{"render --aov nope --out /tmp/x.png", 2, "nope"},
                      BadInput{"render --out /tmp/x.jpg", 2, "x.jpg"},
                      BadInput{"render --scene /nonexistent/scene.gltf --out /tmp/x.png", 1, "scene.gltf"},
                      BadInput{"render --scene builtin:nope --out /tmp/x.png", 1, "nope"},
                      BadInput{"render --camera 99 --out /tmp/x.png --width 8 --height 8", 2, "--camera"},
                      BadInput{"render --device no-such-gpu --out /tmp/x.png", 2, "no-such-gpu"},
                      BadInput{"render --camera-path /nonexistent/path.json --out /tmp/x.png", 1, "path.json"},
                      BadInput{"render --environment 1,1 --out /tmp/x.png --width 8 --height 8", 2, "--environment"},
                      BadInput{"render --environment -1 --out /tmp/x.png --width 8 --height 8", 2, "--environment"},
                      BadInput{"render --history-weight 1.5 --out /tmp/x.png", 2, "--history-weight"},
                      BadInput{"render --light-tiles maybe --out /tmp/x.png", 2, "--light-tiles"},
                      BadInput{"compare /nonexistent/a.exr /nonexistent/b.exr", 1, "a.exr"}));

}  // namespace
}  // namespace restir::test
