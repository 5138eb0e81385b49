// Hostile files for core/: safe_file (FIFOs, devices, directories, full disks, file-size limits,
// no partial output), the JSON nesting scan, the EXR reader (every header field and chunk
// bound of issue 14's fuzzed files), image decoding and the finite-pixel check of `compare`.
// Every reproducer is written by its test into a scratch folder.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <tinyexr.h>

#include "common/hostile.h"
#include "common/test_paths.h"
#include "core/error.h"
#include "core/image.h"
#include "core/image_decode.h"
#include "core/json_limits.h"
#include "core/safe_file.h"
#include "core/stats.h"
#include "scene/camera_path.h"

namespace restir {
namespace {

namespace fs = std::filesystem;
using test::appendPod;
using test::HangGuard;

// The message of the restir::Error thrown by f (empty, and a failure, if none is thrown).
template <typename F>
std::string errorOf(F&& f) {
  HangGuard guard;
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no restir::Error thrown";
  return {};
}

std::string fileContents(const fs::path& p) {
  std::ifstream file(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

// ---- safe_file ------------------------------------------------------------------------------

class CoreSafeFile : public test::ScratchFolder {};

TEST_F(CoreSafeFile, ReadRefusesFifosDevicesAndDirectoriesWithoutBlocking) {
  ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
  fs::create_directories(path("folder"));
  const std::pair<std::string, std::string> cases[] = {
      {path("pipe").string(), "is a FIFO, not a regular file"},
      {"/dev/zero", "is a character device, not a regular file"},
      {path("folder").string(), "is a directory"},
      {path("missing").string(), "No such file or directory"},
  };
  for (const auto& [file, reason] : cases) {
    HangGuard guard;
    std::vector<unsigned char> bytes;
    std::string error;
    EXPECT_FALSE(readRegularFile(file, 1 << 20, bytes, error)) << file;
    EXPECT_EQ(error, reason) << file;
    EXPECT_TRUE(bytes.empty());
  }
}

TEST_F(CoreSafeFile, ReadHonoursTheSizeLimit) {
  const std::string file = write("eleven", std::string(11, 'x'));
  std::vector<unsigned char> bytes;
  std::string error;
  EXPECT_FALSE(readRegularFile(file, 10, bytes, error));
  EXPECT_EQ(error, "is 11 bytes, more than the limit of 10");
  EXPECT_TRUE(readRegularFile(file, 11, bytes, error)) << error;
  EXPECT_EQ(bytes.size(), 11u);
}

TEST_F(CoreSafeFile, WriteToAFullDeviceFailsWithItsReason) {
  const std::string data(100000, 'x');
  EXPECT_EQ(errorOf([&] { writeFileAtomic("/dev/full", data.data(), data.size()); }),
            "/dev/full: cannot write (No space left on device)");
  EXPECT_NO_THROW(writeFileAtomic("/dev/null", data.data(), data.size()));
}

TEST_F(CoreSafeFile, WriteRefusesDirectoriesAndFifos) {
  fs::create_directories(path("folder"));
  EXPECT_EQ(errorOf([&] { writeFileAtomic(path("folder").string(), "x", 1); }),
            path("folder").string() + ": cannot write (is a directory)");
  ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
  EXPECT_EQ(errorOf([&] { writeFileAtomic(path("pipe").string(), "x", 1); }),
            path("pipe").string() + ": cannot write (is a FIFO, not a regular file)");
}

TEST_F(CoreSafeFile, WriteReplacesTheFileAndLeavesNoTemporary) {
  const std::string file = write("out.txt", "old contents");
  writeFileAtomic(file, "new", 3);
  EXPECT_EQ(fileContents(file), "new");
  EXPECT_EQ(filesContaining(".tmp-"), 0u);
  // Through a symbolic link: the link stays, its target gets the bytes.
  fs::create_symlink(file, path("link.txt"));
  writeFileAtomic(path("link.txt").string(), "via link", 8);
  EXPECT_TRUE(fs::is_symlink(path("link.txt")));
  EXPECT_EQ(fileContents(file), "via link");
}

TEST_F(CoreSafeFile, WritePastTheFileSizeLimitLeavesTheOldFileAndNoPartialOne) {
  const std::string file = write("out.png", "the previous image");
  // In a child: RLIMIT_FSIZE makes write() fail with EFBIG once SIGXFSZ is ignored (main()
  // ignores it too). Exit code 0 when everything held.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const std::string data(100000, 'y');
    int code = 1;
    try {
      writeFileAtomic(file, data.data(), data.size());
    } catch (const Error& e) {
      code = std::string(e.what()) == file + ": cannot write (File too large)" ? 0 : 2;
    }
    if (code == 0 && fileContents(file) != "the previous image") code = 3;
    if (code == 0 && filesContaining(".tmp-") != 0) code = 4;
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error, 2: wrong message, 3: old file changed, 4: temporary left";
}

TEST_F(CoreSafeFile, CheckWritableRefusesWhatCannotBeWrittenAndCreatesNothingElse) {
  EXPECT_EQ(errorOf([] { checkWritable("/proc/restir_no_such_folder/stats.json"); })
                .rfind("/proc/restir_no_such_folder/stats.json: cannot create directory /proc/restir_no_such_folder (", 0),
            0u);
  EXPECT_EQ(errorOf([] { checkWritable("/proc/stats.json"); }).rfind("/proc/stats.json: cannot write (", 0), 0u);
  fs::create_directories(path("folder"));
  EXPECT_EQ(errorOf([&] { checkWritable(path("folder").string()); }),
            path("folder").string() + ": cannot write (is a directory)");
  EXPECT_NO_THROW(checkWritable("/dev/full"));  // a device: only its write can tell
  EXPECT_NO_THROW(checkWritable(path("new/sub/out.json").string()));
  EXPECT_TRUE(fs::is_directory(path("new/sub")));
  EXPECT_FALSE(fs::exists(path("new/sub/out.json")));
  EXPECT_EQ(filesContaining(".probe-"), 0u);
}

TEST_F(CoreSafeFile, ImageAndStatsWritersReportAFullDisk) {
  const ImageF image(64, 64);
  EXPECT_EQ(errorOf([&] { writePng("/dev/full", image); }), "/dev/full: cannot write (No space left on device)");
  EXPECT_EQ(errorOf([&] { writeExr("/dev/full", image); }), "/dev/full: cannot write (No space left on device)");
  EXPECT_EQ(errorOf([&] { writeStatsJson("/dev/full", {{"a", 1}}, {}); }),
            "/dev/full: cannot write (No space left on device)");
}

TEST_F(CoreSafeFile, CameraPathFromAFifoOrADeviceFailsAtOnce) {
  ASSERT_EQ(::mkfifo(path("path.json").c_str(), 0600), 0);
  EXPECT_EQ(errorOf([&] { scene::CameraPath::fromFile(path("path.json").string()); }),
            "path.json: cannot read the file (is a FIFO, not a regular file)");
  EXPECT_EQ(errorOf([] { scene::CameraPath::fromFile("/dev/zero"); }),
            "zero: cannot read the file (is a character device, not a regular file)");
  const std::string deep = std::string(1000, '[') + std::string(1000, ']');
  EXPECT_EQ(errorOf([&] { scene::CameraPath::fromJson(deep, "deep.json"); }),
            "deep.json: JSON nests deeper than 64 levels (at byte 64)");
}

// ---- JSON nesting ---------------------------------------------------------------------------

TEST(CoreJsonLimits, CountsArraysAndObjectsButNotBracketsInStrings) {
  EXPECT_EQ(jsonDepthError("[{\"a\":[]}]", 3), "");
  EXPECT_EQ(jsonDepthError("[{\"a\":[]}]", 2), "JSON nests deeper than 2 levels (at byte 6)");
  EXPECT_EQ(jsonDepthError("[\"[[[[{{{{\"]", 1), "");
  // An escaped quote does not end the string; an escaped backslash before the quote does.
  EXPECT_EQ(jsonDepthError(R"(["\"[[[["])", 1), "");
  EXPECT_EQ(jsonDepthError(R"(["\\",[[[]]]])", 3), "JSON nests deeper than 3 levels (at byte 8)");
  // Siblings do not add up: depth is the deepest chain.
  std::string siblings;
  for (int i = 0; i < 1000; ++i) siblings += "[[]],";
  EXPECT_EQ(jsonDepthError("[" + siblings + "[]]", 3), "");
}

// ---- Finite pixels --------------------------------------------------------------------------

TEST(CoreFinitePixels, NanOrInfinitePixelIsNamed) {
  ImageF image(3, 2);
  EXPECT_NO_THROW(requireFinite(image, "ok.exr"));
  image.at(1, 1)[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { requireFinite(image, "ref.exr"); }), "ref.exr: pixel (1, 1) is not finite (NaN)");
  image.at(1, 1)[2] = 0.0f;
  image.at(2, 0)[0] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(errorOf([&] { requireFinite(image, "ref.exr"); }), "ref.exr: pixel (2, 0) is not finite (infinite)");
}

// ---- Image decoding -------------------------------------------------------------------------

class CoreImageDecode : public test::ScratchFolder {};

TEST_F(CoreImageDecode, EveryTruncationAndByteFlipOfAPngFailsCleanlyOrDecodes) {
  ImageF image(9, 7);
  std::mt19937 rng(3);
  for (float& v : image.rgba) v = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
  writePng(path("x.png").string(), image);
  const std::string text = fileContents(path("x.png"));
  const std::vector<unsigned char> png(text.begin(), text.end());
  DecodedImage8 decoded;
  std::string error;
  ASSERT_TRUE(decodeImageRgba8(png.data(), png.size(), ImageLimits{}, decoded, error)) << error;
  EXPECT_EQ(decoded.width, 9u);
  // Cut anywhere before the 12-byte IEND chunk, nothing decodes (stb stops at IEND's type).
  const size_t iend = png.size() - 12;
  for (size_t cut = 0; cut < iend; ++cut)
    EXPECT_FALSE(decodeImageRgba8(png.data(), cut, ImageLimits{}, decoded, error)) << "cut at " << cut;
  for (size_t i = 0; i < png.size(); ++i) {
    std::vector<unsigned char> flipped = png;
    flipped[i] ^= 0x5A;
    decodeImageRgba8(flipped.data(), flipped.size(), ImageLimits{}, decoded, error);
  }
}

// ---- EXR ------------------------------------------------------------------------------------

// An OpenEXR file written field by field, so each test can break one field.
struct ExrSpec {
  uint32_t version = 2;
  std::vector<std::pair<std::string, int32_t>> channels = {{"B", 2}, {"G", 2}, {"R", 2}};  // FLOAT
  int32_t xSampling = 1;
  uint8_t compression = 0;  // NONE
  int32_t xMin = 0, yMin = 0, xMax = 2, yMax = 1;
  bool tiles = false;
};

struct ExrFile {
  std::vector<unsigned char> bytes;
  size_t tableOffset = 0;  // where the chunk offsets start
};

void attribute(std::vector<unsigned char>& out, const std::string& name, const std::string& type,
               const std::vector<unsigned char>& value) {
  out.insert(out.end(), name.begin(), name.end());
  out.push_back(0);
  out.insert(out.end(), type.begin(), type.end());
  out.push_back(0);
  appendPod(out, int32_t(value.size()));
  out.insert(out.end(), value.begin(), value.end());
}

// Pixel (x, y) channel c holds 100 y + 10 x + c, as FLOAT; one scan line per chunk (NONE).
ExrFile makeExr(const ExrSpec& spec) {
  ExrFile file;
  std::vector<unsigned char>& out = file.bytes;
  appendPod(out, uint32_t(20000630));
  appendPod(out, spec.version);
  std::vector<unsigned char> channels;
  for (const auto& [name, type] : spec.channels) {
    channels.insert(channels.end(), name.begin(), name.end());
    channels.push_back(0);
    appendPod(channels, type);
    appendPod(channels, uint32_t(0));
    appendPod(channels, spec.xSampling);
    appendPod(channels, int32_t(1));
  }
  channels.push_back(0);
  attribute(out, "channels", "chlist", channels);
  attribute(out, "compression", "compression", {spec.compression});
  std::vector<unsigned char> box;
  for (int32_t v : {spec.xMin, spec.yMin, spec.xMax, spec.yMax}) appendPod(box, v);
  attribute(out, "dataWindow", "box2i", box);
  attribute(out, "displayWindow", "box2i", box);
  attribute(out, "lineOrder", "lineOrder", {0});
  if (spec.tiles) attribute(out, "tiles", "tiledesc", std::vector<unsigned char>(9, 0));
  out.push_back(0);
  file.tableOffset = out.size();
  const int64_t height = int64_t(spec.yMax) - spec.yMin + 1;
  const int64_t width = int64_t(spec.xMax) - spec.xMin + 1;
  const size_t rows = size_t(std::clamp<int64_t>(height, 0, 64));  // test files stay small
  const size_t tableEnd = out.size() + 8 * rows;
  std::vector<unsigned char> chunks;
  for (size_t row = 0; row < rows; ++row) {
    appendPod(out, uint64_t(tableEnd + chunks.size()));
    std::vector<unsigned char> data;
    for (size_t c = 0; c < spec.channels.size(); ++c)
      for (int64_t x = 0; x < std::min<int64_t>(width, 64); ++x) appendPod(data, float(100 * row + 10 * x + c));
    appendPod(chunks, int32_t(spec.yMin + int32_t(row)));
    appendPod(chunks, int32_t(data.size()));
    chunks.insert(chunks.end(), data.begin(), data.end());
  }
  out.insert(out.end(), chunks.begin(), chunks.end());
  return file;
}

std::string exrError(const std::vector<unsigned char>& bytes) {
  return errorOf([&] { decodeExr(bytes.data(), bytes.size(), "x.exr"); });
}

TEST(CoreExr, FieldByFieldFileDecodes) {
  const ExrFile file = makeExr({});
  const ImageF image = decodeExr(file.bytes.data(), file.bytes.size(), "x.exr");
  ASSERT_EQ(image.width, 3u);
  ASSERT_EQ(image.height, 2u);
  // Channels B, G, R are 0, 1, 2 in the file.
  EXPECT_EQ(image.at(2, 1)[0], 100.0f + 20.0f + 2.0f);
  EXPECT_EQ(image.at(2, 1)[1], 100.0f + 20.0f + 1.0f);
  EXPECT_EQ(image.at(2, 1)[2], 100.0f + 20.0f + 0.0f);
  EXPECT_EQ(image.at(2, 1)[3], 1.0f);
}

TEST(CoreExr, OneLuminanceChannelIsGreyAndAMissingColourChannelIsZero) {
  ExrSpec grey;
  grey.channels = {{"Y", 2}};
  ImageF image = decodeExr(makeExr(grey).bytes.data(), makeExr(grey).bytes.size(), "y.exr");
  EXPECT_EQ(image.at(1, 1)[0], 110.0f);
  EXPECT_EQ(image.at(1, 1)[2], 110.0f);
  EXPECT_EQ(image.at(1, 1)[3], 1.0f);
  ExrSpec red;
  red.channels = {{"R", 2}, {"diffuse.G", 2}};  // a layered channel is not G
  const ExrFile file = makeExr(red);
  image = decodeExr(file.bytes.data(), file.bytes.size(), "r.exr");
  EXPECT_EQ(image.at(1, 1)[0], 110.0f);
  EXPECT_EQ(image.at(1, 1)[1], 0.0f);
  EXPECT_EQ(image.at(1, 1)[3], 1.0f);
}

TEST(CoreExr, UnsupportedLayoutsAreRefusedByName) {
  ExrSpec spec;
  spec.version = 2 | 0x200;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: tiled OpenEXR files are not supported (restir reads scan-line files)");
  spec.version = 2 | 0x800;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: deep OpenEXR files are not supported");
  spec.version = 2 | 0x1000;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: multi-part OpenEXR files are not supported");
  spec.version = 1;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: unsupported OpenEXR version 1");
  spec = {};
  spec.tiles = true;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: tiled OpenEXR files are not supported (restir reads scan-line files)");
  spec = {};
  spec.compression = 4;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: compression PIZ is not supported (restir reads NONE, ZIPS and ZIP)");
  spec = {};
  spec.xSampling = 2;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: channel 'B' is subsampled (not supported)");
  spec = {};
  spec.channels = {{"B", 7}};
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: channel 'B' has unknown pixel type 7");
}

TEST(CoreExr, DataWindowsBeyondTheLimitsOrTheFileAreRefusedBeforeAllocating) {
  ExrSpec spec;
  spec.xMax = 99999;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: dataWindow of 100000 x 2 pixels exceeds the 16384 limit per side");
  spec.xMin = INT_MIN;
  spec.xMax = INT_MAX;
  EXPECT_EQ(exrError(makeExr(spec).bytes),
            "x.exr: dataWindow of 4294967296 x 2 pixels exceeds the 16384 limit per side");
  spec = {};
  spec.xMax = -5;
  EXPECT_EQ(exrError(makeExr(spec).bytes), "x.exr: empty dataWindow");
  // 16384 x 16384 (what 4.7 kB once claimed, growing the process to 22 GB): 16384 chunk offsets
  // cannot fit in a file of a few hundred bytes.
  spec = {};
  spec.xMax = 16383;
  spec.yMax = 16383;
  const std::string message = exrError(makeExr(spec).bytes);
  EXPECT_EQ(message, "x.exr: 16384 chunk offsets do not fit in the file") << message;
}

TEST(CoreExr, ChunkOffsetsSizesAndScanLinesAreCheckedAgainstTheFile) {
  const ExrFile good = makeExr({});
  auto patched = [&](size_t at, auto value) {
    std::vector<unsigned char> bytes = good.bytes;
    std::memcpy(bytes.data() + at, &value, sizeof(value));
    return bytes;
  };
  uint64_t first;
  std::memcpy(&first, good.bytes.data() + good.tableOffset, 8);
  EXPECT_EQ(exrError(patched(good.tableOffset, uint64_t(1) << 40)),
            "x.exr: chunk offset 1099511627776 is outside the file (" + std::to_string(good.bytes.size()) + " bytes)");
  EXPECT_EQ(exrError(patched(good.tableOffset, uint64_t(3))).rfind("x.exr: chunk offset 3 is outside the file", 0), 0u);
  EXPECT_EQ(exrError(patched(size_t(first) + 4, int32_t(1) << 30)),
            "x.exr: chunk 0 of 1073741824 bytes runs past the end of the file");
  EXPECT_EQ(exrError(patched(size_t(first) + 4, int32_t(-8))), "x.exr: chunk 0 of -8 bytes runs past the end of the file");
  EXPECT_EQ(exrError(patched(size_t(first), int32_t(7))),
            "x.exr: chunk 0 starts at scan line 7, outside the dataWindow or off its chunk grid");
  EXPECT_EQ(exrError(patched(size_t(first), int32_t(1))), "x.exr: scan line 1 is stored twice");
  EXPECT_EQ(exrError(patched(size_t(first) + 4, int32_t(8))), "x.exr: chunk 0 holds 8 bytes, its 1 scan line(s) need 36");
  // A header attribute whose size runs past the file.
  std::vector<unsigned char> bytes = good.bytes;
  const size_t sizeField = 8 + std::strlen("channels") + 1 + std::strlen("chlist") + 1;
  const int32_t huge = 1 << 30;
  std::memcpy(bytes.data() + sizeField, &huge, 4);
  EXPECT_EQ(exrError(bytes), "x.exr: header attribute 'channels' of 1073741824 bytes runs past the end of the file");
}

class CoreExrFiles : public test::ScratchFolder {
 protected:
  // restir's own ZIP file (writeExr), 32 x 32: chunks of 16 scan lines.
  std::vector<unsigned char> zipExr(const std::string& name) const {
    ImageF image(32, 32);  // smooth, so that zlib shrinks every chunk
    for (uint32_t y = 0; y < 32; ++y)
      for (uint32_t x = 0; x < 32; ++x)
        for (int c = 0; c < 4; ++c) image.at(x, y)[c] = float(x + y) * 0.25f;
    writeExr(path(name).string(), image);
    const std::string text = fileContents(path(name));
    return std::vector<unsigned char>(text.begin(), text.end());
  }
};

// tests/data/hostile/*.exr come from fuzz/make_seeds.py, an encoder independent of tinyexr and
// of this reader: channel c of pixel (x, y) is 0.25 (x + y) + c in each.
TEST(CoreExrSeeds, IndependentlyEncodedFilesDecodeToTheirValues) {
  struct Seed {
    const char* file;
    uint32_t width, height;
    float r, g, b, a;  // channel offsets added to 0.25 (x + y); a < 0: alpha 1
  };
  const Seed seeds[] = {{"rgb_none_4x3.exr", 4, 3, 2, 1, 0, -1},      // NONE, FLOAT B G R
                        {"y_half_zips_5x4.exr", 5, 4, 0, 0, 0, -1},   // ZIPS, HALF Y
                        {"abgr_zip_16x17.exr", 16, 17, 3, 2, 1, 0}};  // ZIP, FLOAT A B, HALF G R
  for (const Seed& seed : seeds) {
    const ImageF image = readExr((test::dataDir() / "hostile" / seed.file).string());
    ASSERT_EQ(image.width, seed.width) << seed.file;
    ASSERT_EQ(image.height, seed.height) << seed.file;
    for (uint32_t y = 0; y < image.height; ++y) {
      for (uint32_t x = 0; x < image.width; ++x) {
        const float base = 0.25f * float(x + y);
        const float* p = image.at(x, y);
        ASSERT_EQ(p[0], base + seed.r) << seed.file << " " << x << "," << y;
        ASSERT_EQ(p[1], base + seed.g) << seed.file << " " << x << "," << y;
        ASSERT_EQ(p[2], base + seed.b) << seed.file << " " << x << "," << y;
        ASSERT_EQ(p[3], seed.a < 0 ? 1.0f : base + seed.a) << seed.file << " " << x << "," << y;
      }
    }
  }
}

TEST_F(CoreExrFiles, ZipChunksThatCannotInflateToTheirSizeAreRefused) {
  const std::vector<unsigned char> good = zipExr("zip.exr");
  const ImageF decoded = decodeExr(good.data(), good.size(), "zip.exr");
  ASSERT_EQ(decoded.width, 32u);
  // The offset table follows the header: attributes (name\0 type\0 size value) up to a NUL.
  size_t headerEnd = 8;
  while (good[headerEnd] != 0) {  // attribute: name\0 type\0 size value
    headerEnd += std::strlen(reinterpret_cast<const char*>(&good[headerEnd])) + 1;
    headerEnd += std::strlen(reinterpret_cast<const char*>(&good[headerEnd])) + 1;
    int32_t size;
    std::memcpy(&size, &good[headerEnd], 4);
    headerEnd += 4 + size_t(size);
  }
  const size_t table = headerEnd + 1;
  uint64_t chunk;
  std::memcpy(&chunk, &good[table], 8);
  std::vector<unsigned char> tiny = good;
  const int32_t one = 1;
  std::memcpy(&tiny[chunk + 4], &one, 4);
  EXPECT_EQ(errorOf([&] { decodeExr(tiny.data(), tiny.size(), "zip.exr"); }),
            "zip.exr: chunk 0 cannot inflate from 1 to 8192 bytes");
  std::vector<unsigned char> corrupt = good;
  corrupt[chunk + 8] ^= 0xFF;  // the zlib header
  EXPECT_EQ(errorOf([&] { decodeExr(corrupt.data(), corrupt.size(), "zip.exr"); }),
            "zip.exr: corrupt ZIP data in the chunk at scan line 0");
}

TEST_F(CoreExrFiles, EveryTruncationAndByteFlipFailsCleanlyOrDecodes) {
  ImageF image(20, 17);
  std::mt19937 rng(5);
  for (float& v : image.rgba) v = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
  writeExr(path("small.exr").string(), image);
  const std::string text = fileContents(path("small.exr"));
  const std::vector<unsigned char> good(text.begin(), text.end());
  HangGuard guard(120);
  for (size_t cut = 0; cut < good.size(); cut += 3) {
    try {
      decodeExr(good.data(), cut, "cut.exr");
      ADD_FAILURE() << "a file cut at " << cut << " of " << good.size() << " bytes decoded";
    } catch (const Error&) {
    }
  }
  for (size_t i = 0; i < good.size(); i += 2) {
    std::vector<unsigned char> flipped = good;
    flipped[i] ^= 0xA5;
    try {
      decodeExr(flipped.data(), flipped.size(), "flip.exr");
    } catch (const Error&) {
    }
  }
}

TEST_F(CoreExrFiles, HalfFloatsDecodeExactly) {
  // Values a half holds exactly: 1, the largest half, the smallest subnormal, -2, 0.5, infinity.
  const float values[6] = {1.0f, 65504.0f, std::ldexp(1.0f, -24), -2.0f, 0.5f, std::numeric_limits<float>::infinity()};
  std::vector<float> rgb;
  for (float v : values) rgb.insert(rgb.end(), {v, v, v});
  ASSERT_EQ(SaveEXR(rgb.data(), 6, 1, 3, /* save_as_fp16 = */ 1, path("half.exr").c_str(), nullptr), TINYEXR_SUCCESS);
  const ImageF image = readExr(path("half.exr").string());
  for (int x = 0; x < 6; ++x) EXPECT_EQ(image.at(uint32_t(x), 0)[1], values[x]) << x;
}

TEST_F(CoreExrFiles, ZipsFileFromTinyexrRoundTrips) {
  // ZIPS (one scan line per zlib stream), as tinyexr writes it.
  const int width = 20, height = 18;
  std::vector<float> planes[3];
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < width * height; ++i) planes[c].push_back(float(i * 3 + c) * 0.25f);
  float* pointers[3] = {planes[2].data(), planes[1].data(), planes[0].data()};  // B, G, R
  EXRImage exr;
  InitEXRImage(&exr);
  exr.num_channels = 3;
  exr.images = reinterpret_cast<unsigned char**>(pointers);
  exr.width = width;
  exr.height = height;
  EXRHeader header;
  InitEXRHeader(&header);
  header.compression_type = TINYEXR_COMPRESSIONTYPE_ZIPS;
  EXRChannelInfo channels[3] = {};
  int types[3] = {TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT};
  std::strcpy(channels[0].name, "B");
  std::strcpy(channels[1].name, "G");
  std::strcpy(channels[2].name, "R");
  header.num_channels = 3;
  header.channels = channels;
  header.pixel_types = types;
  header.requested_pixel_types = types;
  unsigned char* memory = nullptr;
  const size_t size = SaveEXRImageToMemory(&exr, &header, &memory, nullptr);
  ASSERT_GT(size, 0u);
  const ImageF image = decodeExr(memory, size, "zips.exr");
  std::free(memory);
  ASSERT_EQ(image.width, uint32_t(width));
  for (int i = 0; i < width * height; ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(image.rgba[size_t(i) * 4 + size_t(c)], planes[c][size_t(i)]) << i;
}

}  // namespace
}  // namespace restir
