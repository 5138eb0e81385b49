// The restir executable on hostile input, end to end (issue 14): a FIFO or /dev/zero as the
// scene, a full device or a file-size limit as the output, an unwritable --stats path, a NaN or
// malformed reference for `compare`, URIs leaving the scene's folder. Each ends with one line on
// stderr naming the problem and exit code 1, promptly, and leaves no output file behind.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "common/hostile.h"
#include "common/run_command.h"
#include "core/image.h"

namespace restir::test {
namespace {

namespace fs = std::filesystem;

class CliHostile : public ScratchFolder {
 protected:
  // Runs restir with `args`, killed after 60 s (a hang fails instead of stalling the suite).
  RunResult restir(const std::string& args, const std::string& prefix = "") {
    return runCommand(prefix + "timeout 60 " + std::string(RESTIR_BINARY) + " " + args);
  }
  // The run failed with exit code 1 and one line containing `part`.
  void expectOneLineError(const RunResult& r, const std::string& part) {
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_EQ(lineCount(r.output), 1) << r.output;
    EXPECT_EQ(r.output.rfind("restir: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << "expected '" << part << "' in: " << r.output;
  }
  std::string small() const { return "render --scene builtin:plane --width 8 --height 8 --quiet "; }
};

TEST_F(CliHostile, FifoAsTheSceneFailsWithoutWaitingForAWriter) {
  ASSERT_EQ(::mkfifo(path("scene.gltf").c_str(), 0600), 0);
  const RunResult r = restir("render --scene " + path("scene.gltf").string() + " --out " + path("o.png").string());
  expectOneLineError(r, "scene.gltf: cannot read the file (is a FIFO, not a regular file)");
  EXPECT_FALSE(fs::exists(path("o.png")));
}

TEST_F(CliHostile, DevZeroAsTheSceneFailsAtOnce) {
  fs::create_symlink("/dev/zero", path("zero.glb"));
  const RunResult r = restir("render --scene " + path("zero.glb").string() + " --out " + path("o.png").string());
  expectOneLineError(r, "zero.glb: cannot read the file (is a character device, not a regular file)");
}

TEST_F(CliHostile, DeeplyNestedSceneFailsWithoutCrashing) {
  std::string text = quadGltf().dump();
  text.pop_back();
  text += ",\"extras\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  const std::string scene = write("deep.gltf", text);
  expectOneLineError(restir("render --scene " + scene + " --out " + path("o.png").string()),
                     "deep.gltf: JSON nests deeper than 64 levels");
}

TEST_F(CliHostile, FullDeviceAsTheOutputIsAnError) {
  // The device, through links with an image extension: written directly, every write checked.
  fs::create_symlink("/dev/full", path("full.png"));
  expectOneLineError(restir(small() + "--out " + path("full.png").string()), "cannot write (No space left on device)");
  fs::create_symlink("/dev/full", path("full.exr"));
  expectOneLineError(restir(small() + "--out " + path("full.exr").string()), "cannot write (No space left on device)");
}

// Through `compare --heatmap`, which writes a PNG without Vulkan: lavapipe backs device memory
// with memfd files, which RLIMIT_FSIZE limits too (it then dies of SIGBUS while allocating;
// docs/reliability.md), so a render cannot run under a small `ulimit -f`.
TEST_F(CliHostile, FileSizeLimitLeavesThePreviousOutputAndNoPartialFile) {
  ImageF a(256, 256), b(256, 256);
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    a.rgba[i] = float(i % 97) / 97.0f;  // a heat map of 256 x 256 varied pixels: far beyond 8 KiB
    b.rgba[i] = float(i % 89) / 89.0f;
  }
  writeExr(path("a.exr").string(), a);
  writeExr(path("b.exr").string(), b);
  const std::string heatmap = write("heat.png", "the previous heat map");
  // stdout (the metrics) discarded, stderr kept.
  const RunResult r = runCommand("ulimit -f 8; { timeout 60 " + std::string(RESTIR_BINARY) + " compare " +
                                 path("a.exr").string() + " " + path("b.exr").string() + " --heatmap " + heatmap +
                                 " 2>&1 1>/dev/null; }");
  expectOneLineError(r, "heat.png: cannot write (File too large)");
  std::ifstream file(heatmap);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()),
            "the previous heat map");
  EXPECT_EQ(filesContaining(".tmp-"), 0u);
}

TEST_F(CliHostile, UnwritableStatsPathFailsBeforeRendering) {
  const std::string out = path("o.png").string();
  const RunResult r = restir(small() + "--frames 3 --out " + out + " --stats /proc/restir_no_such/stats.json");
  expectOneLineError(r, "/proc/restir_no_such/stats.json: cannot create directory");
  EXPECT_FALSE(fs::exists(out)) << "the image was rendered and written before the stats path was checked";
}

TEST_F(CliHostile, CompareAgainstANanReferenceIsAnErrorNotPsnrInf) {
  ImageF image(4, 4);
  for (float& v : image.rgba) v = 0.5f;
  writeExr(path("test.exr").string(), image);
  image.at(2, 3)[1] = std::numeric_limits<float>::quiet_NaN();
  writeExr(path("nan.exr").string(), image);
  const RunResult r = restir("compare " + path("test.exr").string() + " " + path("nan.exr").string());
  expectOneLineError(r, "nan.exr: pixel (2, 3) is not finite (NaN)");
  EXPECT_EQ(r.output.find("PSNR"), std::string::npos);
}

TEST_F(CliHostile, CompareOnAMalformedExrIsAnError) {
  ImageF image(4, 4);
  writeExr(path("test.exr").string(), image);
  std::string bytes;
  {
    std::ifstream file(path("test.exr"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  bytes[5] = 0x02;  // the version field's tiled flag
  write("tiled.exr", bytes);
  expectOneLineError(restir("compare " + path("test.exr").string() + " " + path("tiled.exr").string()),
                     "tiled.exr: tiled OpenEXR files are not supported");
  ASSERT_EQ(::mkfifo(path("pipe.exr").c_str(), 0600), 0);
  expectOneLineError(restir("compare " + path("test.exr").string() + " " + path("pipe.exr").string()),
                     "pipe.exr: cannot open (is a FIFO, not a regular file)");
}

TEST_F(CliHostile, UrisOutsideTheSceneFolderNeedAllowOutsideUris) {
  write("shared/quad.bin", quadBin());
  const std::string scene = write("scene/quad.gltf", quadGltf("../shared/quad.bin").dump());
  const std::string out = path("o.png").string();
  expectOneLineError(restir("render --scene " + scene + " --width 8 --height 8 --quiet --out " + out),
                     "external file '../shared/quad.bin' resolves outside the scene's folder");
  const RunResult allowed =
      restir("render --scene " + scene + " --width 8 --height 8 --quiet --allow-outside-uris --out " + out);
  EXPECT_EQ(allowed.exitCode, 0) << allowed.output;
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace restir::test
