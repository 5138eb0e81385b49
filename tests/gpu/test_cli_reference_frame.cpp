// CliReferenceFrame.*: reference mode renders the frame realtime mode writes (the camera and
// animation time of frame --frames - 1), --freeze-frame holds a run at one frame so --accumulate
// converges to it, and `compare --json` writes the worst-pixel statistics. Through the restir
// executable, on builtin:default (its sphere orbits, so the animation time shows).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "common/run_command.h"
#include "core/image.h"
#include "core/metrics.h"
#include "scene/camera_path.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

constexpr const char* kSize = "--width 64 --height 36";

RunResult run(const std::string& args) { return runCommand(std::string(RESTIR_BINARY) + " " + args); }

std::filesystem::path tempDir() {
  auto dir = std::filesystem::temp_directory_path() / ("restir_cli_frame_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Renders with `args` to dir/name.exr and reads it back.
ImageF render(const std::string& name, const std::string& args) {
  const std::string out = (tempDir() / (name + ".exr")).string();
  const RunResult r = run(fmt::format("render --scene builtin:default {} --quiet --validate {} --out {}", kSize, args, out));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  return readExr(out);
}

// A one-keyframe camera path holding orbit frame `frame` of builtin:default's base camera
// (the path `--camera-path orbit` follows), built here with scene::CameraPath.
std::string stillCameraOfOrbitFrame(int frame) {
  const scene::Scene scene = scene::loadScene("builtin:default");
  const scene::Camera& base = scene.cameras.front();
  const scene::CameraPath orbit = scene::CameraPath::orbit(base, scene.bounds());
  const scene::CameraPath::Keyframe& key = orbit.keyframes().at(size_t(frame));
  EXPECT_EQ(key.frame, float(frame));
  const auto vec = [](const glm::vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
  const nlohmann::json path = {
      {"keyframes", {{{"frame", 0}, {"position", vec(key.position)}, {"target", vec(key.target)}, {"up", vec(key.up)}}}}};
  const std::string file = (tempDir() / fmt::format("orbit_frame_{}.json", frame)).string();
  std::ofstream(file) << path.dump();
  return file;
}

TEST(CliReferenceFrame, ReferenceOfAnOrbitEqualsTheStillReferenceFromItsLastFramesCamera) {
  const std::string still9 = stillCameraOfOrbitFrame(9);
  const std::string ref = "--mode reference --bounces 1 --spp 16";
  const ImageF orbit = render("ref_orbit10", ref + " --seed 3 --camera-path orbit --frames 10");
  const ImageF still = render("ref_still9", ref + " --seed 3 --camera-path " + still9 + " --frames 10");
  const ImageF otherSeed = render("ref_orbit10_seed4", ref + " --seed 4 --camera-path orbit --frames 10");
  // Same seed, same camera (up to float rounding of the keyframe): the same samples, so the two
  // differ far less than two seeds' noise does. (Before reference mode followed --frames, the
  // orbit render showed frame 0's view: a different picture.)
  const double noise = compareImages(orbit, otherSeed).relMse;
  const double same = compareImages(orbit, still).relMse;
  RecordProperty("rel_mse_same_camera", std::to_string(same));
  RecordProperty("rel_mse_other_seed", std::to_string(noise));
  EXPECT_GT(noise, 0.0);
  EXPECT_LT(same, 0.05 * noise) << "same " << same << " noise " << noise;
}

TEST(CliReferenceFrame, ReferenceAndRealtimeShowTheSameLastFrame) {
  // The G-buffer of the written frame: the same camera and instance positions in both modes,
  // bit for bit; a 1-frame run shows another view.
  const ImageF reference = render("albedo_ref", "--mode reference --spp 1 --aov albedo --camera-path orbit --frames 10");
  const ImageF realtime = render("albedo_rt", "--direct preview --aov albedo --camera-path orbit --frames 10");
  const ImageF realtime0 = render("albedo_rt0", "--direct preview --aov albedo --camera-path orbit --frames 1");
  EXPECT_EQ(compareImages(reference, realtime).rmse, 0.0);
  EXPECT_GT(compareImages(realtime0, realtime).rmse, 0.01);
}

TEST(CliReferenceFrame, ReferenceUsesTheLastFramesAnimationTime) {
  // One still camera, --frames 10 against --frames 1: only the orbiting sphere moves (0.18 rad
  // about the room's axis at 2.5 m: 0.45 m, a few pixels here), so some pixels differ (none
  // would if the animation time were frame 0's) and most do not.
  const std::string still9 = stillCameraOfOrbitFrame(9);
  const std::string args = "--mode reference --spp 1 --aov albedo --camera-path " + still9;
  const ImageF time9 = render("albedo_t9", args + " --frames 10");
  const ImageF time0 = render("albedo_t0", args + " --frames 1");
  size_t differing = 0;
  for (size_t i = 0; i < time9.rgba.size(); i += 4) differing += time9.rgba[i] != time0.rgba[i] ? 1 : 0;
  const size_t pixels = time9.rgba.size() / 4;
  RecordProperty("pixels_moved", std::to_string(differing));
  EXPECT_GT(differing, 0u);
  EXPECT_LT(differing, pixels / 10);
}

TEST(CliReferenceFrame, FreezeFrameShowsThatFrameAndAccumulatesItsRunningMean) {
  // --freeze-frame 9 over 3 frames shows orbit frame 9 exactly as a 10-frame run writes it.
  const ImageF frozen = render("freeze_albedo", "--direct preview --aov albedo --camera-path orbit --freeze-frame 9 --frames 3");
  const ImageF frame9 = render("frame9_albedo", "--direct preview --aov albedo --camera-path orbit --frames 10");
  EXPECT_EQ(compareImages(frozen, frame9).rmse, 0.0);
  // The frozen scene is still, so --accumulate takes the running mean (with --history-weight 0
  // a moving scene would restart every frame). Means of nested runs of n and N frames of one
  // stream differ by sigma^2 (1/n - 1/N): against N = 32, n = 4 gives 0.22 sigma^2 and n = 1
  // 0.97 sigma^2, a ratio of 0.23 (about 1 without accumulation).
  const std::string args = "--direct ris --accumulate --history-weight 0 --camera-path orbit --freeze-frame 9 --frames ";
  const ImageF one = render("freeze_acc1", args + "1");
  const ImageF four = render("freeze_acc4", args + "4");
  const ImageF many = render("freeze_acc32", args + "32");
  const double ratio = compareImages(four, many).relMse / compareImages(one, many).relMse;
  RecordProperty("ratio_4_to_1", std::to_string(ratio));
  EXPECT_LT(ratio, 0.45);
  EXPECT_GT(ratio, 0.1);
}

TEST(CliReferenceFrame, CompareJsonHoldsTheWorstPixelStatistics) {
  // A 20 x 10 reference of 0.5 and a test image equal to it but for one pixel, (7, 3), of 1.5:
  // that pixel's relative squared error is 1 / (0.25 + 0.01) on each channel, the relMSE that
  // over 200 pixels, and the worst 1 % (2 pixels) hold all of it.
  ImageF reference(20, 10), test(20, 10);
  for (size_t i = 0; i < reference.rgba.size(); ++i) reference.rgba[i] = test.rgba[i] = (i % 4 == 3) ? 1.0f : 0.5f;
  for (int c = 0; c < 3; ++c) test.at(7, 3)[c] = 1.5f;
  const auto dir = tempDir();
  writeExr((dir / "cmp_test.exr").string(), test);
  writeExr((dir / "cmp_ref.exr").string(), reference);
  const std::string json = (dir / "cmp" / "out.json").string();
  const RunResult r = run(fmt::format("compare {} {} --json {}", (dir / "cmp_test.exr").string(),
                                      (dir / "cmp_ref.exr").string(), json));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("worst 1% share: 1.0000"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
  const double pixelError = 1.0 / 0.26;
  EXPECT_NEAR(j["rel_mse"].get<double>(), pixelError / 200.0, 1e-9);
  EXPECT_NEAR(j["pixel_rel_mse_max"].get<double>(), pixelError, 1e-6);
  EXPECT_NEAR(j["worst_1pct_share"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["pixel_rel_mse_p99"].get<double>(), 0.0);  // rank 197.01 of 199: between two zeros
  EXPECT_EQ(j["worst_pixel"]["x"].get<int>(), 7);
  EXPECT_EQ(j["worst_pixel"]["y"].get<int>(), 3);
  EXPECT_NEAR(j["worst_pixel"]["test"].get<double>(), 1.5, 1e-6);
  EXPECT_NEAR(j["worst_pixel"]["reference"].get<double>(), 0.5, 1e-6);
  EXPECT_NEAR(j["mean_ratio"].get<double>(), (0.5 + 1.0 / 200.0) / 0.5, 1e-6);
  EXPECT_EQ(j["width"].get<int>(), 20);
  // Identical images: PSNR is infinite, written as null.
  const RunResult same = run(fmt::format("compare {0} {0} --json {1}", (dir / "cmp_ref.exr").string(), json));
  ASSERT_EQ(same.exitCode, 0) << same.output;
  const nlohmann::json k = nlohmann::json::parse(std::ifstream(json));
  EXPECT_TRUE(k["psnr_db"].is_null());
  EXPECT_EQ(k["rel_mse"].get<double>(), 0.0);
  EXPECT_EQ(k["worst_1pct_share"].get<double>(), 0.0);
}

TEST(CliReferenceFrame, CompareLuminanceIgnoresColourButNotBrightness) {
  // Test: pixel (2, 1) pure red (1, 0, 0), reference: grey of the same luminance; every other
  // pixel 10 % brighter than the reference's 0.5 grey. In RGB the red pixel dominates; in
  // luminance it is exact and the rest hold the error: 0.05^2 / (0.25 + 0.01) per pixel.
  ImageF reference(10, 5), test(10, 5);
  for (size_t i = 0; i < reference.rgba.size(); ++i) {
    reference.rgba[i] = (i % 4 == 3) ? 1.0f : 0.5f;
    test.rgba[i] = (i % 4 == 3) ? 1.0f : 0.55f;
  }
  const float y = 0.2126f;  // luminance of (1, 0, 0)
  for (int c = 0; c < 3; ++c) {
    reference.at(2, 1)[c] = y;
    test.at(2, 1)[c] = c == 0 ? 1.0f : 0.0f;
  }
  const auto dir = tempDir();
  writeExr((dir / "lum_test.exr").string(), test);
  writeExr((dir / "lum_ref.exr").string(), reference);
  const std::string json = (dir / "lum.json").string();
  const auto compare = [&](const std::string& flags) {
    const RunResult r = run(fmt::format("compare {} {} --json {} {}", (dir / "lum_test.exr").string(),
                                        (dir / "lum_ref.exr").string(), json, flags));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return nlohmann::json::parse(std::ifstream(json));
  };
  const nlohmann::json rgb = compare(""), lum = compare("--luminance");
  EXPECT_EQ(rgb["channels"].get<std::string>(), "rgb");
  EXPECT_EQ(lum["channels"].get<std::string>(), "luminance");
  EXPECT_EQ(rgb["worst_pixel"]["x"].get<int>(), 2);
  const double grey = 0.05 * 0.05 / 0.26;
  EXPECT_NEAR(lum["rel_mse"].get<double>(), grey * 49.0 / 50.0, 1e-6);
  EXPECT_NEAR(lum["pixel_rel_mse_max"].get<double>(), grey, 1e-6);
  // In RGB the red pixel errs by (1 - y)^2 on red and y^2 on green and blue, each over y^2 + 0.01.
  const double yd = y;
  const double red = ((1.0 - yd) * (1.0 - yd) + 2.0 * yd * yd) / (yd * yd + 0.01) / 3.0;
  EXPECT_NEAR(rgb["rel_mse"].get<double>(), (red + 49.0 * grey) / 50.0, 1e-6);
  EXPECT_NEAR(rgb["pixel_rel_mse_max"].get<double>(), red, 1e-5);
}

TEST(CliReferenceFrame, FreezeFrameOutOfRangeIsOneLine) {
  const RunResult r = run("render --freeze-frame -2 --out /tmp/x.png");  // -1 is "off"
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("--freeze-frame"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace restir::test
