// `restir view` end to end under a private Xvfb display: its scripted screenshots against
// `restir render` of the same settings, the panel, scripted setting changes, and the one-line
// failures (no display, restir-headless). Also the shared tone-map header against core/image.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <stb_image.h>

#include "app/viewer/panel_layout.h"
#include "common/environment_test_maps.h"
#include "common/run_command.h"
#include "core/image.h"
#include "shared/tonemap.h"

namespace restir::test {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kWidth = 160, kHeight = 120;




fs::path tempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::temp_directory_path() /
                 ("restir_viewer_" + std::to_string(::getpid()) + "_" + (info ? info->name() : "x"));
  fs::create_directories(dir);
  return dir;
}

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    if (::access((dirs.substr(start, end - start) + "/" + program).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

// An 8-bit RGB image as stored in a PNG (no decoding), for exact comparisons.
struct Bytes {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  int at(int x, int y, int c) const { return rgb[(size_t(y) * size_t(width) + size_t(x)) * 3 + size_t(c)]; }
};

Bytes readBytes(const fs::path& path) {
  Bytes b;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &b.width, &b.height, &channels, 3);
  if (!data) return b;
  b.rgb.assign(data, data + size_t(b.width) * size_t(b.height) * 3);
  stbi_image_free(data);
  return b;
}

// What core/image.cpp's writePng stores for one channel.
int expectedByte(float linear, float exposure, bool aces, bool srgb) {
  float v = linear * std::exp2(exposure);
  v = aces ? acesFilmic(v) : std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f);
  if (srgb) v = linearToSrgb(v);
  return int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

struct Difference {
  int max = 0;
  double mean = 0.0;
  size_t pixelsDiffering = 0;
};

// Over the columns [x0, x1) of two same-sized images.
Difference compare(const Bytes& a, const Bytes& b, int x0, int x1) {
  Difference d;
  size_t count = 0;
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = x0; x < x1; ++x) {
      bool differs = false;
      for (int c = 0; c < 3; ++c) {
        const int e = std::abs(a.at(x, y, c) - b.at(x, y, c));
        d.max = std::max(d.max, e);
        sum += e;
        ++count;
        differs = differs || e != 0;
      }
      d.pixelsDiffering += differs;
    }
  }
  d.mean = count ? sum / double(count) : 0.0;
  return d;
}

// An Xvfb server on a free display number (Xvfb -displayfd picks it), for one test.
class XvfbTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!onPath("Xvfb")) GTEST_SKIP() << "Xvfb is not installed (apt-get install xvfb); viewer tests need a display";
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    m_pid = ::fork();
    ASSERT_GE(m_pid, 0);
    if (m_pid == 0) {
      ::close(fds[0]);
      const int devnull = ::open("/dev/null", O_WRONLY);
      ::dup2(devnull, 1);
      ::dup2(devnull, 2);
      const std::string fd = std::to_string(fds[1]);
      ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x1024x24", "-nolisten", "tcp",
               static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    char c = 0;
    while (::poll(&p, 1, 20000) > 0 && ::read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    ::close(fds[0]);
    ASSERT_FALSE(number.empty()) << "Xvfb did not report a display number within 20 s";
    m_display = ":" + number;
  }

  void TearDown() override {
    if (m_pid > 0) {
      ::kill(m_pid, SIGTERM);
      ::waitpid(m_pid, nullptr, 0);
    }
  }

  RunResult view(const std::string& args) const {
    return runCommand("DISPLAY=" + m_display + " " + RESTIR_BINARY + " view --quiet " + args);
  }

  static std::string size() { return " --width " + std::to_string(kWidth) + " --height " + std::to_string(kHeight); }

  pid_t m_pid = -1;
  std::string m_display;
};

TEST(ViewerCli, NoDisplayFailsWithOneLine) {
  const RunResult r = runCommand(std::string("env -u DISPLAY -u WAYLAND_DISPLAY ") + RESTIR_BINARY + " view");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("no display"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restir render"), std::string::npos) << r.output;
}

TEST(ViewerCli, HeadlessBinaryHasNoViewer) {
  const RunResult r = runCommand(std::string(RESTIR_HEADLESS_BINARY) + " view --scene builtin:default");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("this build has no viewer (use restir)"), std::string::npos) << r.output;
}

TEST(ViewerCli, HelpListsView) {
  const RunResult r = runCommand(std::string(RESTIR_BINARY) + " --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find("view"), std::string::npos) << r.output;
}

TEST(ViewerCli, BadScriptLineNamesFileAndLine) {
  const fs::path script = tempDir() / "bad.txt";
  std::ofstream(script) << "frame 1\nzoom 3\n";
  // The script is parsed before the display is opened, so no display is needed.
  const RunResult r = runCommand(std::string("env -u DISPLAY ") + RESTIR_BINARY + " view --script " + script.string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("bad.txt:2: unknown command 'zoom'"), std::string::npos) << r.output;
}

// The present shader's header computes what core/image.cpp computes (float against double).
TEST(ViewerToneMap, SharedHeaderMatchesPngWriter) {
  for (int i = 0; i <= 4000; ++i) {
    const float x = float(i) / 400.0f;  // 0 .. 10
    EXPECT_NEAR(shared::tonemapAces(x), acesFilmic(x), 1e-6f) << x;
    const float u = float(i) / 4000.0f;
    EXPECT_NEAR(shared::tonemapLinearToSrgb(u), linearToSrgb(u), 2e-6f) << u;
  }
}

// --frames 3 --no-panel shows what `restir render --frames 3` writes: the EXRs are the same
// renderer's output, and the PNGs the same formula, evaluated in float on the GPU and in
// double on the CPU, so a channel can differ by at most one step where a value rounds
// differently (values within ~1e-6 of a rounding boundary: rare).
TEST_F(XvfbTest, NoPanelScreenshotMatchesRender) {
  const fs::path dir = tempDir();
  const RunResult v = view(size() + " --frames 3 --no-panel --screenshot " + (dir / "view.png").string());
  ASSERT_EQ(v.exitCode, 0) << v.output;
  const std::string render = std::string(RESTIR_BINARY) + " render --quiet --frames 3" + size() + " --out ";
  ASSERT_EQ(runCommand(render + (dir / "render.png").string()).exitCode, 0);
  ASSERT_EQ(runCommand(render + (dir / "render.exr").string()).exitCode, 0);

  const ImageF viewExr = readExr((dir / "view.exr").string());
  const ImageF renderExr = readExr((dir / "render.exr").string());
  ASSERT_EQ(viewExr.width, kWidth);
  ASSERT_EQ(viewExr.height, kHeight);
  EXPECT_EQ(viewExr.rgba, renderExr.rgba) << "the viewer's linear output differs from restir render";

  const Bytes shown = readBytes(dir / "view.png"), written = readBytes(dir / "render.png");
  ASSERT_EQ(shown.width, int(kWidth));
  ASSERT_EQ(shown.height, int(kHeight));
  ASSERT_EQ(written.width, int(kWidth));
  const Difference d = compare(shown, written, 0, shown.width);
  EXPECT_LE(d.max, 1);
  EXPECT_LT(d.mean, 0.01);
  EXPECT_LT(d.pixelsDiffering, size_t(kWidth * kHeight) / 100);
  double sum = 0.0;
  for (uint8_t b : shown.rgb) sum += b;
  EXPECT_GT(sum / double(shown.rgb.size()), 5.0) << "the window shows a black image";
}

// The panel changes the pixels inside panel_layout.h's rectangle and none outside it.
TEST_F(XvfbTest, PanelDrawsOnlyInsideItsRectangle) {
  const fs::path dir = tempDir();
  ASSERT_EQ(view(size() + " --frames 2 --screenshot " + (dir / "panel.png").string()).exitCode, 0);
  ASSERT_EQ(view(size() + " --frames 2 --no-panel --screenshot " + (dir / "plain.png").string()).exitCode, 0);
  const Bytes panel = readBytes(dir / "panel.png"), plain = readBytes(dir / "plain.png");
  ASSERT_EQ(panel.width, int(kWidth));
  ASSERT_EQ(plain.width, int(kWidth));
  const app::PanelRect rect = app::panelRect(kWidth, kHeight);
  ASSERT_EQ(rect.x, 0u);
  ASSERT_GT(rect.width, 0u);
  ASSERT_LT(rect.width, kWidth);
  const Difference inside = compare(panel, plain, 0, int(rect.width));
  const Difference outside = compare(panel, plain, int(rect.width), int(kWidth));
  EXPECT_GT(inside.pixelsDiffering, size_t(rect.width * rect.height) / 2) << "the panel was not drawn";
  EXPECT_EQ(outside.max, 0) << outside.pixelsDiffering << " pixels outside the panel changed";
}

// `set exposure 2` multiplies the linear output by 4 before the tone map: the window shows
// exactly what writePng gives for the same linear image at exposure 2.
TEST_F(XvfbTest, ScriptedExposureChangeTakesEffect) {
  const fs::path dir = tempDir();
  const fs::path script = dir / "exposure.txt";
  std::ofstream(script) << "frame 3\nscreenshot " << (dir / "before.png").string() << "\nset exposure 2\nscreenshot "
                        << (dir / "after.png").string() << "\nquit\n";
  const RunResult r = view(size() + " --no-panel --script " + script.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const ImageF linear = readExr((dir / "after.exr").string());
  const Bytes before = readBytes(dir / "before.png"), after = readBytes(dir / "after.png");
  ASSERT_EQ(after.width, int(kWidth));
  int maxError = 0;
  double sumBefore = 0.0, sumAfter = 0.0;
  for (uint32_t y = 0; y < kHeight; ++y) {
    for (uint32_t x = 0; x < kWidth; ++x) {
      for (int c = 0; c < 3; ++c) {
        const int want = expectedByte(linear.at(x, y)[c], /* exposure = */ 2.0f, /* aces = */ true, /* srgb = */ true);
        maxError = std::max(maxError, std::abs(after.at(int(x), int(y), c) - want));
        sumBefore += before.at(int(x), int(y), c);
        sumAfter += after.at(int(x), int(y), c);
      }
    }
  }
  EXPECT_LE(maxError, 1);
  EXPECT_GT(sumAfter, sumBefore * 1.2) << "exposure 2 should brighten the image";
}

// `set aov normal` switches the window to the normal view: 0.5 n + 0.5, no tone map.
TEST_F(XvfbTest, ScriptedAovChangeShowsNormals) {
  const fs::path dir = tempDir();
  const fs::path script = dir / "aov.txt";
  std::ofstream(script) << "frame 2\nset aov normal\nframe 1\nscreenshot " << (dir / "normal.png").string() << "\n";
  const RunResult r = view(size() + " --no-panel --script " + script.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const ImageF normals = readExr((dir / "normal.exr").string());
  const Bytes shown = readBytes(dir / "normal.png");
  ASSERT_EQ(shown.width, int(kWidth));
  int maxError = 0;
  double length = 0.0;
  for (uint32_t y = 0; y < kHeight; ++y) {
    for (uint32_t x = 0; x < kWidth; ++x) {
      const float* n = normals.at(x, y);
      length += std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
      for (int c = 0; c < 3; ++c) {
        const int want = expectedByte(0.5f * n[c] + 0.5f, 0.0f, /* aces = */ false, /* srgb = */ false);
        maxError = std::max(maxError, std::abs(shown.at(int(x), int(y), c) - want));
      }
    }
  }
  EXPECT_LE(maxError, 1);
  EXPECT_GT(length / double(kWidth * kHeight), 0.5) << "the EXR should hold unit normals on most pixels";
}

// A scripted `key R` resets the camera and the output stays the scene camera's view.
TEST_F(XvfbTest, ResetKeyKeepsSceneCamera) {
  const fs::path dir = tempDir();
  const fs::path script = dir / "reset.txt";
  std::ofstream(script) << "frame 1\nkey R\nframe 1\nscreenshot " << (dir / "reset.png").string() << "\n";
  ASSERT_EQ(view(size() + " --no-panel --script " + script.string()).exitCode, 0);
  ASSERT_EQ(view(size() + " --no-panel --frames 2 --screenshot " + (dir / "plain.png").string()).exitCode, 0);
  EXPECT_EQ(readExr((dir / "reset.exr").string()).rgba, readExr((dir / "plain.exr").string()).rgba);
}

// `resize` rebuilds the swapchain and the Renderer at the new size: the output is what
// `restir render` gives at that size (the new Renderer starts at frame 0; `set time 0` puts the
// animation clock, which runs on, back where render starts it).
TEST_F(XvfbTest, ResizeRendersAtTheNewSize) {
  const fs::path dir = tempDir();
  const fs::path script = dir / "resize.txt";
  std::ofstream(script) << "frame 1\nresize 120 90\nset time 0\nframe 2\nscreenshot " << (dir / "small.png").string() << "\n";
  const RunResult r = view(size() + " --no-panel --script " + script.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const RunResult ref = runCommand(std::string(RESTIR_BINARY) + " render --quiet --frames 2 --width 120 --height 90 --out " +
                                   (dir / "render.exr").string());
  ASSERT_EQ(ref.exitCode, 0) << ref.output;
  const Bytes shown = readBytes(dir / "small.png");
  EXPECT_EQ(shown.width, 120);
  EXPECT_EQ(shown.height, 90);
  const ImageF viewExr = readExr((dir / "small.exr").string());
  ASSERT_EQ(viewExr.width, 120u);
  ASSERT_EQ(viewExr.height, 90u);
  EXPECT_EQ(viewExr.rgba, readExr((dir / "render.exr").string()).rgba);
}

// `set NAME VALUE` reaches every setting by its command-line name: a scene setting loads the
// scene again (a new Renderer from frame 0, clock reset as in ResizeRendersAtTheNewSize), and a
// renderer setting applies live; the output is what `restir render` gives with the same flags.
TEST_F(XvfbTest, ScriptSetReloadsTheSceneAndAppliesLiveSettings) {
  const fs::path dir = tempDir();
  const fs::path script = dir / "set.txt";
  std::ofstream(script) << "frame 1\nset scene builtin:plane\nset environment 0.5,0.7,1\nset direct ris\n"
                           "set candidates 4\nset time 0\nframe 2\nscreenshot " << (dir / "plane.png").string() << "\n";
  const RunResult r = view(size() + " --no-panel --script " + script.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const RunResult ref = runCommand(std::string(RESTIR_BINARY) + " render --quiet --frames 2" + size() +
                                   " --scene builtin:plane --environment 0.5,0.7,1 --direct ris --candidates 4 --out " +
                                   (dir / "render.exr").string());
  ASSERT_EQ(ref.exitCode, 0) << ref.output;
  EXPECT_EQ(readExr((dir / "plane.exr").string()).rgba, readExr((dir / "render.exr").string()).rgba);
}

// The environment's rotation, intensity and visibility change live from the script (the viewer
// says so; the scene is not loaded again), and the frames after the change are the ones `restir
// render` renders with the new settings from the start.
TEST_F(XvfbTest, ScriptedEnvironmentChangesApplyLive) {
  const fs::path dir = tempDir();
  SkyWithSun sky;
  sky.sunDirection = glm::normalize(glm::vec3(0.0f, 1.0f, 1.0f));
  sky.sunAngularRadius = 0.1f;
  sky.sunRadiance = glm::vec3(30.0f);
  const std::string map = (dir / "sky.hdr").string();
  writeHdrFile(map, 64, 32, rasterizeMap(64, 32, sky));
  const fs::path script = dir / "environment.txt";
  std::ofstream(script) << "frame 2\nset environment-rotation 120\nset environment-intensity 0.5\n"
                           "set environment-visible off\nframe 2\nscreenshot " << (dir / "live.png").string() << "\n";
  const std::string scene = " --scene builtin:plane --environment " + map;
  // Not --quiet: the log line tells a live change from a reload.
  const RunResult r = runCommand("DISPLAY=" + m_display + " " + RESTIR_BINARY + " view" + scene + size() +
                                 " --no-panel --script " + script.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("rotation 120 degrees, intensity 0.5, background hidden (applied live)"), std::string::npos)
      << r.output;
  const RunResult ref = runCommand(std::string(RESTIR_BINARY) + " render --quiet --frames 2" + size() + scene +
                                   " --environment-rotation 120 --environment-intensity 0.5 --environment-visible off"
                                   " --out " + (dir / "render.exr").string());
  ASSERT_EQ(ref.exitCode, 0) << ref.output;
  EXPECT_EQ(readExr((dir / "live.exr").string()).rgba, readExr((dir / "render.exr").string()).rgba);
}

}  // namespace
}  // namespace restir::test
