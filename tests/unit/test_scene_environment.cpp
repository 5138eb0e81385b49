// SceneEnvironment.*: scene::EnvironmentMap and its loaders: .hdr and .exr files written by the
// test-map generator come back with row 0 at the zenith and in the documented directions, the
// RGBE decoder agrees with stb_image's, rotation and intensity act as documented, and malformed
// files (truncated at every byte, wrong magic, huge or bad dimensions, NaN and Inf) give a
// one-line restir::Error naming the file instead of a hang or a crash.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

// The renderer's stb_image is built for PNG only (core/third_party_impl.cpp); this test compiles
// a private copy with the HDR decoder, only to cross-check the RGBE decoder against it on
// well-formed files.
#define STB_IMAGE_STATIC
#define STBI_ONLY_HDR
#define STBI_NO_STDIO
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

#include "common/environment_test_maps.h"
#include "core/error.h"
#include "scene/environment_map.h"
#include "shared/environment.h"

namespace fs = std::filesystem;

namespace restir::scene {
namespace {

using glm::vec2;
using glm::vec3;

class SceneEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_dir = fs::temp_directory_path() / ("restir_scene_environment_" + std::to_string(getpid()) + "_" + info->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }
  std::string file(const std::string& name) const { return (m_dir / name).string(); }

  fs::path m_dir;
};

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

std::vector<uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A Radiance file: the standard header, a resolution line, then raw pixel bytes.
std::vector<uint8_t> hdrBytes(const std::string& resolution, const std::vector<uint8_t>& pixels,
                              const std::string& format = "FORMAT=32-bit_rle_rgbe\n") {
  const std::string header = "#?RADIANCE\n# test\n" + format + "\n" + resolution + "\n";
  std::vector<uint8_t> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), pixels.begin(), pixels.end());
  return bytes;
}

struct Failure {
  std::string message;
  int exitCode = 0;
  double milliseconds = 0.0;
};

// The restir::Error thrown by f; fails the test if f returns or throws anything else.
template <typename F>
Failure failureOf(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  Failure out;
  try {
    f();
    ADD_FAILURE() << "no restir::Error thrown";
  } catch (const restir::Error& e) {
    out.message = e.what();
    out.exitCode = e.exitCode();
  }
  out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

// One line, naming `name`, exit code 1.
void expectFileError(const Failure& f, const std::string& name, const std::string& what) {
  EXPECT_EQ(f.message.rfind(name + ": ", 0), 0u) << what << ": " << f.message;
  EXPECT_EQ(f.message.find('\n'), std::string::npos) << what << ": " << f.message;
  EXPECT_EQ(f.exitCode, 1) << what << ": " << f.message;
}

std::vector<vec3> positiveMap(uint32_t w, uint32_t h, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<vec3> texels(size_t(w) * h);
  for (vec3& c : texels) c = vec3(unit(gen), unit(gen), unit(gen)) * std::pow(10.0f, 6.0f * unit(gen) - 3.0f);
  texels[1] = vec3(0.0f);  // exponent 0: black
  return texels;
}

// RGBE keeps 8 bits of the largest component: decoded values are within 1/256 of it.
void expectRgbeClose(const std::vector<vec3>& got, const std::vector<vec3>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    const float top = std::max({want[i].x, want[i].y, want[i].z});
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[i][c], want[i][c], top / 256.0f + 1e-30f) << "texel " << i << " c " << c;
  }
}

TEST_F(SceneEnvironment, HdrRoundTripRunLengthAndFlat) {
  // Width 32: stb_image_write writes adaptive run-length scanlines; width 4: flat pixels.
  for (const uint32_t w : {32u, 4u}) {
    const uint32_t h = 8;
    const auto texels = positiveMap(w, h, 7 + w);
    const std::string path = file("map" + std::to_string(w) + ".hdr");
    restir::test::writeHdrFile(path, w, h, texels);
    const EnvironmentMap map = loadEnvironmentMap(path);
    EXPECT_EQ(map.width(), w);
    EXPECT_EQ(map.height(), h);
    expectRgbeClose(map.texels(), texels);
    EXPECT_EQ(map.texels()[1], vec3(0.0f));
  }
}

TEST_F(SceneEnvironment, RgbeDecoderAgreesWithStbImage) {
  // stb_image converts m 2^(e-136); Radiance's reader (and this one) adds half a step:
  // (m + 1/2) 2^(e-136). So the difference is the same half step in all three components.
  const uint32_t w = 64, h = 16;
  const std::string path = file("stb.hdr");
  restir::test::writeHdrFile(path, w, h, positiveMap(w, h, 3));
  const std::vector<uint8_t> bytes = readBytes(path);
  const RgbImage mine = decodeRadianceHdr(bytes, path);
  int sw = 0, sh = 0, comp = 0;
  float* theirs = stbi_loadf_from_memory(bytes.data(), int(bytes.size()), &sw, &sh, &comp, 3);
  ASSERT_NE(theirs, nullptr);
  ASSERT_EQ(sw, int(w));
  ASSERT_EQ(sh, int(h));
  for (size_t i = 0; i < mine.texels.size(); ++i) {
    const vec3 stb(theirs[i * 3], theirs[i * 3 + 1], theirs[i * 3 + 2]);
    const vec3 d = mine.texels[i] - stb;
    const float top = std::max({mine.texels[i].x, mine.texels[i].y, mine.texels[i].z});
    if (top == 0.0f) {
      EXPECT_EQ(stb, vec3(0.0f));
      continue;
    }
    EXPECT_GT(d.x, 0.0f) << i;
    EXPECT_LE(d.x, top / 256.0f) << i;
    EXPECT_EQ(d.x, d.y) << i;
    EXPECT_EQ(d.x, d.z) << i;
  }
  stbi_image_free(theirs);
}

TEST_F(SceneEnvironment, OldStyleRunLengthScanlines) {
  // Radiance's old code: (1, 1, 1, n) repeats the previous pixel n << shift times, the shift
  // growing by 8 per consecutive run. 300 = 1 + 43 + (1 << 8).
  const std::vector<uint8_t> row = {10, 20, 30, 130, 1, 1, 1, 43, 1, 1, 1, 1};
  std::vector<uint8_t> pixels;
  for (int y = 0; y < 2; ++y) pixels.insert(pixels.end(), row.begin(), row.end());
  const RgbImage image = decodeRadianceHdr(hdrBytes("-Y 2 +X 300", pixels), "old.hdr");
  ASSERT_EQ(image.texels.size(), 600u);
  const float scale = std::ldexp(1.0f, 130 - 136);
  const vec3 want(10.5f * scale, 20.5f * scale, 30.5f * scale);
  for (const vec3& c : image.texels) ASSERT_EQ(c, want);
}

TEST_F(SceneEnvironment, RowZeroIsTheZenithAndTheCentreColumnLooksDownMinusZ) {
  const uint32_t w = 32, h = 16;
  // Row 0 bright red (the zenith), one bright green texel on the centre column's right side just
  // above the horizon, one blue texel at u = 3/4 + half a texel (+X).
  std::vector<vec3> texels(w * h, vec3(0.01f));
  for (uint32_t x = 0; x < w; ++x) texels[x] = vec3(8.0f, 0.0f, 0.0f);
  texels[7 * w + 16] = vec3(0.0f, 8.0f, 0.0f);
  texels[8 * w + 24] = vec3(0.0f, 0.0f, 8.0f);
  for (const std::string ext : {".hdr", ".exr"}) {
    const std::string path = file("axes" + ext);
    if (ext == ".hdr") restir::test::writeHdrFile(path, w, h, texels);
    else restir::test::writeExrFile(path, w, h, texels);
    EnvironmentMap map = loadEnvironmentMap(path);
    EXPECT_GT(map.radiance(vec3(0.0f, 1.0f, 0.0f)).x, 7.9f) << ext << ": zenith";
    EXPECT_LT(map.radiance(vec3(0.0f, -1.0f, 0.0f)).x, 0.1f) << ext << ": nadir";
    // Texel (16, 7): centre uv (16.5/32, 7.5/16) is 5.6 degrees right of -Z, 5.6 degrees up.
    const float s = std::sin(shared::kPi / 32.0f), c = std::cos(shared::kPi / 32.0f);
    const vec3 green(s * c, s, -c * c);
    EXPECT_GT(map.radiance(green).y, 7.0f) << ext;
    EXPECT_LT(map.radiance(vec3(-green.x, green.y, green.z)).y, 1.0f) << ext << ": mirrored in x";
    EXPECT_LT(map.radiance(vec3(green.x, green.y, -green.z)).y, 1.0f) << ext << ": behind";
    // Texel (24, 8): 5.6 degrees past +X towards +Z, 5.6 degrees below the horizon.
    const vec3 blue(c * c, -s, s * c);
    EXPECT_GT(map.radiance(blue).z, 7.0f) << ext;
    // Turned by +90 degrees about +Y: +X goes to -Z, so the blue texel moves there.
    map.setRotationDegrees(90.0f);
    const vec3 turned(blue.z, blue.y, -blue.x);
    EXPECT_GT(map.radiance(turned).z, 7.0f) << ext << ": rotated";
    EXPECT_LT(map.radiance(blue).z, 1.0f) << ext << ": rotated away";
  }
}

TEST_F(SceneEnvironment, SamplesOfOneBrightTexelComeFromItsDirection) {
  // All the light in texel (5, 3) of 16x8 (and its bilinear spread over the 3x3 block): the mean
  // sampled direction lies within a texel of its centre, before and after a 90-degree turn.
  const uint32_t w = 16, h = 8;
  std::vector<vec3> texels(w * h, vec3(0.0f));
  texels[3 * w + 5] = vec3(100.0f);
  EnvironmentMap map(w, h, texels, "one texel");
  const vec3 centre = shared::environmentMapDirectionFromUv(vec2(5.5f / w, 3.5f / h));
  for (const float degrees : {0.0f, 90.0f}) {
    map.setRotationDegrees(degrees);
    const float c = std::cos(glm::radians(degrees)), s = std::sin(glm::radians(degrees));
    const vec3 want(c * centre.x + s * centre.z, centre.y, -s * centre.x + c * centre.z);
    std::mt19937 gen(1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    vec3 mean(0.0f);
    for (int i = 0; i < 20000; ++i) {
      const EnvironmentSample smp = map.sample(vec2(unit(gen), unit(gen)), unit(gen), vec2(unit(gen), unit(gen)));
      mean += smp.direction;
    }
    mean = glm::normalize(mean);
    EXPECT_LT(std::acos(std::min(1.0f, glm::dot(mean, want))), 0.5f * shared::kPi / h) << degrees << " degrees";
  }
}

TEST_F(SceneEnvironment, ExrRoundTripIsExact) {
  const uint32_t w = 24, h = 12;
  const auto texels = positiveMap(w, h, 5);
  const std::string path = file("map.exr");
  restir::test::writeExrFile(path, w, h, texels);
  const EnvironmentMap map = loadEnvironmentMap(path);
  ASSERT_EQ(map.width(), w);
  ASSERT_EQ(map.height(), h);
  for (size_t i = 0; i < texels.size(); ++i) ASSERT_EQ(map.texels()[i], texels[i]) << i;
}

TEST_F(SceneEnvironment, ExrNegativeValuesBecomeZero) {
  auto texels = positiveMap(8, 4, 9);
  texels[5] = vec3(-1e-4f, 0.5f, -2.0f);
  const std::string path = file("negative.exr");
  restir::test::writeExrFile(path, 8, 4, texels);
  const EnvironmentMap map = loadEnvironmentMap(path);
  EXPECT_EQ(map.texels()[5], vec3(0.0f, 0.5f, 0.0f));
  EXPECT_EQ(map.texels()[6], texels[6]);
}

TEST_F(SceneEnvironment, ExrNanOrInfIsAnErrorNamingFileAndTexel) {
  const float values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()};
  for (const float bad : values) {
    auto texels = positiveMap(8, 4, 11);
    texels[2 * 8 + 6] = vec3(0.5f, bad, 0.5f);
    const std::string path = file("bad.exr");
    restir::test::writeExrFile(path, 8, 4, texels);
    const Failure f = failureOf([&] { loadEnvironmentMap(path); });
    expectFileError(f, path, "non-finite EXR");
    EXPECT_NE(f.message.find("texel (6, 2)"), std::string::npos) << f.message;
  }
}

TEST_F(SceneEnvironment, ExrHugeDataWindowFailsBeforeReading) {
  const std::string path = file("huge.exr");
  restir::test::writeExrFile(path, 16, 8, positiveMap(16, 8, 13));
  std::vector<uint8_t> bytes = readBytes(path);
  // The dataWindow attribute: name, type "box2i", size 16, then xMin yMin xMax yMax (int32).
  const std::string key = "dataWindow";
  const auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(at, bytes.end());
  const size_t values = size_t(at - bytes.begin()) + key.size() + 1 + std::strlen("box2i") + 1 + 4;
  const int32_t window[4] = {0, 0, 999999, 499999};
  std::memcpy(&bytes[values], window, sizeof(window));
  writeBytes(path, bytes);
  const Failure f = failureOf([&] { loadEnvironmentMap(path); });
  expectFileError(f, path, "huge EXR");
  EXPECT_NE(f.message.find("1000000x500000"), std::string::npos) << f.message;
  std::printf("[ error    ] %.2f ms: %s\n", f.milliseconds, f.message.c_str());
}

TEST_F(SceneEnvironment, ExrTruncatedOrWrongMagicIsAnError) {
  const std::string good = file("good.exr");
  restir::test::writeExrFile(good, 32, 16, positiveMap(32, 16, 17));
  const std::vector<uint8_t> bytes = readBytes(good);
  for (const size_t keep : {size_t(0), size_t(3), size_t(40), bytes.size() / 2, bytes.size() - 1}) {
    const std::string path = file("cut" + std::to_string(keep) + ".exr");
    writeBytes(path, std::vector<uint8_t>(bytes.begin(), bytes.begin() + std::ptrdiff_t(keep)));
    expectFileError(failureOf([&] { loadEnvironmentMap(path); }), path, "EXR cut at " + std::to_string(keep));
  }
  const std::string text = file("text.exr");
  writeBytes(text, {'h', 'e', 'l', 'l', 'o', '\n'});
  expectFileError(failureOf([&] { loadEnvironmentMap(text); }), text, "text as EXR");
}

TEST_F(SceneEnvironment, HdrTruncatedAtEveryByteIsAnError) {
  // A run-length file (width 32) and a flat one (width 4): every proper prefix fails cleanly.
  for (const uint32_t w : {32u, 4u}) {
    const std::string good = file("good.hdr");
    restir::test::writeHdrFile(good, w, 4, positiveMap(w, 4, 19));
    const std::vector<uint8_t> bytes = readBytes(good);
    double slowest = 0.0;
    for (size_t keep = 0; keep < bytes.size(); ++keep) {
      const std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + std::ptrdiff_t(keep));
      const Failure f = failureOf([&] { decodeRadianceHdr(prefix, "cut.hdr"); });
      expectFileError(f, "cut.hdr", "cut at " + std::to_string(keep) + " of " + std::to_string(bytes.size()));
      slowest = std::max(slowest, f.milliseconds);
    }
    EXPECT_EQ(decodeRadianceHdr(bytes, "good.hdr").texels.size(), w * 4u);
    std::printf("[ error    ] width %u: %zu prefixes rejected, slowest %.3f ms\n", w, bytes.size(), slowest);
  }
}

TEST_F(SceneEnvironment, HdrMalformedHeadersAreErrors) {
  const std::vector<uint8_t> flatPixel(4 * 4 * 2, 128);
  struct Case {
    const char* what;
    std::vector<uint8_t> bytes;
    const char* mentions;
  };
  auto text = [](const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); };
  std::vector<Case> cases = {
      {"empty file", {}, "not a Radiance HDR file"},
      {"text", text("hello world\n"), "not a Radiance HDR file"},
      {"PNG signature", {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}, "not a Radiance HDR file"},
      {"OpenEXR magic", {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0}, "not a Radiance HDR file"},
      {"no blank line", text("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n"), "truncated header"},
      {"header line without end", text("#?RADIANCE\nFORMAT=32-bit_rle_rgbe"), "truncated header"},
      {"endless header line", text("#?RADIANCE\n" + std::string(10000, 'x') + "\n\n-Y 4 +X 4\n"), "too long"},
      {"XYZE pixels", hdrBytes("-Y 2 +X 4", flatPixel, "FORMAT=32-bit_rle_xyze\n"), "32-bit_rle_xyze"},
      {"flipped rows", hdrBytes("+Y 2 +X 4", flatPixel), "orientation"},
      {"mirrored columns", hdrBytes("-Y 2 -X 4", flatPixel), "orientation"},
      {"transposed", hdrBytes("+X 4 -Y 2", flatPixel), "orientation"},
      {"letters for a size", hdrBytes("-Y two +X 4", flatPixel), "resolution"},
      {"negative height", hdrBytes("-Y -2 +X 4", flatPixel), "resolution"},
      {"missing width", hdrBytes("-Y 2 +X", flatPixel), "resolution"},
      {"ten-digit size", hdrBytes("-Y 9999999999 +X 4", flatPixel), "resolution"},
      {"zero height", hdrBytes("-Y 0 +X 4", flatPixel), "empty"},
      {"height past the limit", hdrBytes("-Y 8193 +X 16", flatPixel), "larger than"},
      {"width past the limit", hdrBytes("-Y 4 +X 16385", flatPixel), "larger than"},
      {"huge", hdrBytes("-Y 999999999 +X 999999999", flatPixel), "larger than"},
  };
  // Run-length data errors, width 32: a scanline's declared length, runs and dumps past the end,
  // and zero counts up to the end of the file (stb_image loops forever on those).
  std::vector<uint8_t> rle = {2, 2, 0, 31};
  cases.push_back({"scanline length", hdrBytes("-Y 1 +X 32", rle), "length 31"});
  rle = {2, 2, 0, 32, 128 + 40, 7};
  cases.push_back({"run past the end", hdrBytes("-Y 1 +X 32", rle), "past the end"});
  rle = {2, 2, 0, 32, 40};
  cases.push_back({"dump past the end", hdrBytes("-Y 1 +X 32", rle), "past the end"});
  rle = {2, 2, 0, 32, 0, 0, 0, 0, 0, 0};
  cases.push_back({"zero counts to the end", hdrBytes("-Y 1 +X 32", rle), "truncated"});
  cases.push_back({"old run before any pixel", hdrBytes("-Y 1 +X 4", {1, 1, 1, 3}), "before the first pixel"});
  cases.push_back({"old run past the scanline", hdrBytes("-Y 1 +X 4", {9, 9, 9, 130, 1, 1, 1, 4}), "past the end"});
  for (const Case& c : cases) {
    const Failure f = failureOf([&] { decodeRadianceHdr(c.bytes, "bad.hdr"); });
    expectFileError(f, "bad.hdr", c.what);
    EXPECT_NE(f.message.find(c.mentions), std::string::npos) << c.what << ": " << f.message;
    std::printf("[ error    ] %-26s %.3f ms: %s\n", c.what, f.milliseconds, f.message.c_str());
  }
}

TEST_F(SceneEnvironment, FileErrorsNameTheFile) {
  const Failure missing = failureOf([&] { loadEnvironmentMap(file("missing.hdr")); });
  expectFileError(missing, file("missing.hdr"), "missing .hdr");
  EXPECT_NE(missing.message.find("cannot open"), std::string::npos) << missing.message;
  const Failure missingExr = failureOf([&] { loadEnvironmentMap(file("missing.exr")); });
  expectFileError(missingExr, file("missing.exr"), "missing .exr");
  fs::create_directory(m_dir / "dir.hdr");
  expectFileError(failureOf([&] { loadEnvironmentMap(file("dir.hdr")); }), file("dir.hdr"), "directory");
  const Failure png = failureOf([&] { loadEnvironmentMap(file("sky.png")); });
  EXPECT_EQ(png.exitCode, 2) << png.message;
  EXPECT_NE(png.message.find("use .hdr or .exr"), std::string::npos) << png.message;
  // Upper-case extensions are the same formats.
  const std::string upper = file("SKY.HDR");
  restir::test::writeHdrFile(upper, 8, 4, positiveMap(8, 4, 23));
  EXPECT_EQ(loadEnvironmentMap(upper).width(), 8u);
}

TEST(SceneEnvironmentMap, ConstructorRejectsBadTexels) {
  const auto nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<vec3> texels(8, vec3(1.0f));
  texels[5] = vec3(1.0f, nan, 1.0f);
  expectFileError(failureOf([&] { EnvironmentMap(4, 2, texels, "m"); }), "m", "NaN");
  texels[5] = vec3(-0.5f, 1.0f, 1.0f);
  expectFileError(failureOf([&] { EnvironmentMap(4, 2, texels, "m"); }), "m", "negative");
  expectFileError(failureOf([&] { EnvironmentMap(4, 3, std::vector<vec3>(8, vec3(1.0f)), "m"); }), "m", "count");
  expectFileError(failureOf([&] { EnvironmentMap(0, 3, {}, "m"); }), "m", "zero width");
  expectFileError(failureOf([&] { EnvironmentMap(kMaxEnvironmentWidth + 1, 1, {}, "m"); }), "m", "too wide");
}

TEST(SceneEnvironmentMap, InfoIntensityAndRotation) {
  const uint32_t w = 16, h = 8;
  std::vector<vec3> texels(w * h, vec3(0.25f));
  texels[2 * w + 3] = vec3(50.0f);
  EnvironmentMap map(w, h, texels, "m");
  map.setIntensity(3.0f);
  map.setRotationDegrees(90.0f);
  const shared::EnvironmentMapInfo e = map.info();
  EXPECT_EQ(e.width, w);
  EXPECT_EQ(e.height, h);
  EXPECT_EQ(e.intensity, 3.0f);
  EXPECT_NEAR(e.rotationCos, 0.0f, 1e-7f);
  EXPECT_NEAR(e.rotationSin, 1.0f, 1e-7f);
  EXPECT_EQ(e.averageRadiance, map.averageRadiance());
  // Intensity scales the radiance and leaves the density alone.
  const vec3 d = glm::normalize(vec3(0.3f, 0.7f, -0.2f));
  const vec3 before = map.radiance(d);
  const float pdfBefore = map.pdf(d);
  map.setIntensity(6.0f);
  EXPECT_NEAR(map.radiance(d).x, 2.0f * before.x, 1e-5f * before.x);
  EXPECT_EQ(map.pdf(d), pdfBefore);
  // The average radiance is the filtered map's integral over 4 pi: more than the sky alone.
  EXPECT_GT(map.averageRadiance().x, 0.25f);
  // 16 bytes a texel for RGBA32F and 16 for the alias entry.
  EXPECT_EQ(map.gpuBytes(), size_t(w) * h * 32);
}

}  // namespace
}  // namespace restir::scene
