// SceneHostile.*: glTF files made to attack the loader (issue 14), each written by its test
// into a scratch folder: stack exhaustion by nesting, byte ranges that wrap around 2^64, GLB
// chunks longer than the file, FIFOs, devices and directories as URIs, URIs leaving the scene's
// folder, decompression bombs, non-PNG/JPEG images, float overflow, and data reused until the
// geometry explodes. Each must fail (or warn, for textures) with one line naming the problem,
// quickly, without touching memory it does not own (the sanitizer build runs these too).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "common/hostile.h"
#include "common/test_paths.h"
#include "core/error.h"
#include "core/image_decode.h"
#include "scene/loader.h"

namespace restir::scene {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::appendPod;
using test::dataUri;
using test::HangGuard;

class SceneHostile : public test::ScratchFolder {
 protected:
  // Loads `file` (a path in the folder) expecting an Error; returns its message after checking
  // that it is one line, starts with the file name and has exit code 1.
  std::string loadError(const std::string& file, const LoadOptions& options = {}) {
    HangGuard guard;
    try {
      loadScene(file, options);
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(fs::path(file).filename().string() + ": ", 0), 0u) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(e.exitCode(), 1) << message;
      return message;
    }
    ADD_FAILURE() << file << " loaded without an error";
    return {};
  }
  std::string loadError(const std::string& name, const json& gltf, const LoadOptions& options = {}) {
    return loadError(write(name, gltf.dump()), options);
  }

  // Loads a scene that must load; returns it.
  Scene load(const std::string& name, const json& gltf, const LoadOptions& options = {}) {
    HangGuard guard;
    return loadScene(write(name, gltf.dump()), options);
  }
};

bool anyWarningHas(const Scene& scene, const std::string& part) {
  return std::any_of(scene.warnings.begin(), scene.warnings.end(),
                     [&](const std::string& w) { return w.find(part) != std::string::npos; });
}

std::string joinedWarnings(const Scene& scene) {
  std::string all;
  for (const std::string& w : scene.warnings) all += w + " | ";
  return all;
}

// ---- Nesting --------------------------------------------------------------------------------

TEST_F(SceneHostile, ExtrasNesting100000ArraysIsRefusedBeforeParsing) {
  json gltf = test::quadGltf();
  std::string text = gltf.dump();
  text.pop_back();  // the closing brace
  text += ",\"extras\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  const std::string message = loadError(write("deep_extras.gltf", text));
  EXPECT_NE(message.find("JSON nests deeper than 64 levels"), std::string::npos) << message;
}

TEST_F(SceneHostile, NodeExtensionsNesting20000ObjectsIsRefused) {
  std::string nested;
  for (int i = 0; i < 20000; ++i) nested += "{\"a\":";
  nested += '0';
  nested.append(20000, '}');
  std::string text = test::quadGltf().dump();
  const std::string node = "\"nodes\":[{\"mesh\":0";
  text.replace(text.find(node), node.size(), node + ",\"extensions\":{\"EXT_x\":" + nested + "}");
  const std::string message = loadError(write("deep_extensions.gltf", text));
  EXPECT_NE(message.find("JSON nests deeper than 64 levels"), std::string::npos) << message;
}

TEST_F(SceneHostile, DeepJsonInsideAGlbIsRefusedToo) {
  const std::string text = "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(5000, '[') +
                           std::string(5000, ']') + "}";
  const std::string message = loadError(write("deep.glb", test::glb(text)));
  EXPECT_NE(message.find("JSON nests deeper than 64 levels"), std::string::npos) << message;
}

TEST_F(SceneHostile, ExtrasNestedJustBelowTheLimitStillLoad) {
  // The document, "extras" and 60 arrays: 61 levels.
  std::string text = test::quadGltf().dump();
  text.pop_back();
  text += ",\"extras\":" + std::string(60, '[') + std::string(60, ']') + "}";
  HangGuard guard;
  EXPECT_EQ(loadScene(write("fine.gltf", text)).triangleCount(), 2u);
}

// ---- GLB chunks -----------------------------------------------------------------------------

TEST_F(SceneHostile, GlbBinChunkLengthCountingItsOwnHeaderIsRefused) {
  json gltf = test::quadGltf();
  gltf["buffers"][0].erase("uri");
  std::vector<unsigned char> bytes = test::glb(gltf.dump(), test::quadBin());
  // The BIN chunk's length field: the 8 bytes of its own header added (tinygltf accepts this and
  // copies 8 bytes from beyond the payload).
  uint32_t jsonLength;
  std::memcpy(&jsonLength, bytes.data() + 12, 4);
  uint32_t binLength;
  std::memcpy(&binLength, bytes.data() + 20 + jsonLength, 4);
  binLength += 8;
  std::memcpy(bytes.data() + 20 + jsonLength, &binLength, 4);
  const std::string message = loadError(write("bin_too_long.glb", bytes));
  EXPECT_NE(message.find("BIN chunk of 68 bytes does not fit"), std::string::npos) << message;
}

TEST_F(SceneHostile, GlbHeaderLengthBeyondTheFileIsRefused) {
  json gltf = test::quadGltf();
  std::vector<unsigned char> bytes = test::glb(gltf.dump());
  const uint32_t claimed = uint32_t(bytes.size() + 4096);
  std::memcpy(bytes.data() + 8, &claimed, 4);
  const std::string message = loadError(write("long_header.glb", bytes));
  EXPECT_NE(message.find("truncated GLB: header says"), std::string::npos) << message;
}

TEST_F(SceneHostile, ValidGlbWithBinChunkLoads) {
  json gltf = test::quadGltf();
  gltf["buffers"][0].erase("uri");
  HangGuard guard;
  EXPECT_EQ(loadScene(write("fine.glb", test::glb(gltf.dump(), test::quadBin()))).triangleCount(), 2u);
}

// ---- Byte ranges and counts -----------------------------------------------------------------

TEST_F(SceneHostile, AccessorByteOffsetNear2To64DoesNotWrapPastTheRangeCheck) {
  // With each count, byteOffset + 12 (count - 1) + 12 is 2^64 + 47 or 2^64 + 8: computed
  // unchecked it wraps to a few bytes, inside the 48-byte bufferView, and positions were then
  // read from up to 4 GiB before the buffer.
  const std::pair<uint64_t, uint64_t> cases[] = {{~uint64_t(0), 4},
                                                 {~uint64_t(0) - (uint64_t(1) << 32) + 1, 357913942},
                                                 {~uint64_t(0) - 65535, 5462}};
  for (const auto& [offset, count] : cases) {
    json gltf = test::quadGltf();
    gltf["accessors"][0]["byteOffset"] = offset;
    gltf["accessors"][0]["count"] = count;
    const std::string message = loadError("offset.gltf", gltf);
    EXPECT_NE(message.find("accessor 0 reads past the end of bufferView 0 (needs more than 2^64 bytes, has 48)"),
              std::string::npos)
        << offset << ": " << message;
  }
  // Without the wrap, the same offsets are simply too far.
  json gltf = test::quadGltf();
  gltf["accessors"][0]["byteOffset"] = ~uint64_t(0) - (uint64_t(1) << 32) + 1;
  const std::string message = loadError("far.gltf", gltf);
  EXPECT_NE(message.find("accessor 0 reads past the end of bufferView 0 (needs 18446744069414584368 bytes, has 48)"),
            std::string::npos)
      << message;
}

TEST_F(SceneHostile, AccessorWithoutBufferViewCannotClaimMoreElementsThanTheFileHasBytes) {
  json gltf = test::quadGltf();
  gltf["accessors"][0].erase("bufferView");
  gltf["accessors"][0]["count"] = 200000000;
  const std::string message = loadError("no_view.gltf", gltf);
  EXPECT_NE(message.find("accessor 0 has 200000000 elements but no bufferView"), std::string::npos) << message;
}

TEST_F(SceneHostile, IndexPropertyBeyondIntIsRefusedNotTruncated) {
  json gltf = test::quadGltf();
  gltf["nodes"][0]["mesh"] = uint64_t(4294967296);  // tinygltf's int would make it mesh 0
  std::string message = loadError("mesh_index.gltf", gltf);
  EXPECT_NE(message.find("\"mesh\": 4294967296 is out of range"), std::string::npos) << message;

  gltf = test::quadGltf();
  gltf["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = int64_t(-4294967296);
  message = loadError("attribute_index.gltf", gltf);
  EXPECT_NE(message.find("\"POSITION\": -4294967296 is out of range"), std::string::npos) << message;
}

// An index accessor of unsigned ints (6 indices) with one sparse substitution; `target` is the
// sparse index, `value` the index it writes.
json sparseIndexQuad(uint32_t target, uint32_t value) {
  std::vector<unsigned char> bin;
  const float positions[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  for (float v : positions) appendPod(bin, v);
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) appendPod(bin, i);
  appendPod(bin, target);
  appendPod(bin, value);
  json gltf = test::quadGltf();
  gltf["buffers"][0] = {{"byteLength", bin.size()}, {"uri", dataUri(bin)}};
  gltf["bufferViews"] = json::parse(R"([
      {"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24},
      {"buffer": 0, "byteOffset": 72, "byteLength": 4}, {"buffer": 0, "byteOffset": 76, "byteLength": 4}])");
  gltf["accessors"][1] = json::parse(R"({"bufferView": 1, "componentType": 5125, "count": 6, "type": "SCALAR",
      "sparse": {"count": 1, "indices": {"bufferView": 2, "componentType": 5125}, "values": {"bufferView": 3}}})");
  return gltf;
}

TEST_F(SceneHostile, SparseIndexValue0xFFFFFFFFStaysAnIntegerAndIsOutOfRange) {
  // Through float, 0xFFFFFFFF would be an undefined conversion (it became index 0).
  const std::string message = loadError("sparse_value.gltf", sparseIndexQuad(2, 0xFFFFFFFFu));
  EXPECT_NE(message.find("index 4294967295 >= vertex count 4"), std::string::npos) << message;
}

TEST_F(SceneHostile, SparseTarget0xFFFFFFFFIsOutOfRange) {
  const std::string message = loadError("sparse_target.gltf", sparseIndexQuad(0xFFFFFFFFu, 1));
  EXPECT_NE(message.find("sparse index 4294967295 >= count 6"), std::string::npos) << message;
}

TEST_F(SceneHostile, SparseIndexSubstitutionIsApplied) {
  // Index 2 (the third of 0 1 2 0 2 3) becomes 3: triangle (0, 1, 3).
  LoadOptions options;
  options.sortTriangles = false;
  const Scene scene = load("sparse_ok.gltf", sparseIndexQuad(2, 3), options);
  const Primitive& primitive = scene.meshes[0].primitives[0];
  ASSERT_EQ(primitive.indices.size(), 6u);
  // No normals: flat-shaded and un-indexed, so compare positions.
  EXPECT_EQ(primitive.vertices[2].position, glm::vec3(-1, 1, 0));
}

TEST_F(SceneHostile, ImageBufferViewOutsideItsBufferIsRefusedBeforeTinygltfReadsIt) {
  // tinygltf passes &buffer.data[byteOffset] to the image callback while it parses, before any
  // validation: the view is checked against the buffer's declared byteLength first.
  json gltf = test::quadGltf();
  gltf["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", uint64_t(1) << 40}, {"byteLength", 16}});
  gltf["images"] = json::array({{{"bufferView", 2}, {"mimeType", "image/png"}}});
  const std::string message = loadError("image_view.gltf", gltf);
  EXPECT_NE(message.find("bufferView 2 (bytes 1099511627776..1099511627792) is out of range of buffer 0 (60 bytes)"),
            std::string::npos)
      << message;
}

// ---- External files -------------------------------------------------------------------------

TEST_F(SceneHostile, BufferUriNamingADirectoryIsRefused) {
  fs::create_directories(path("folder.bin"));
  const std::string message = loadError("dir.gltf", test::quadGltf("folder.bin"));
  EXPECT_NE(message.find("'folder.bin' is a directory"), std::string::npos) << message;
}

TEST_F(SceneHostile, BufferUriNamingAFifoIsRefusedWithoutWaitingForAWriter) {
  ASSERT_EQ(::mkfifo(path("pipe.bin").c_str(), 0600), 0);
  const std::string message = loadError("fifo.gltf", test::quadGltf("pipe.bin"));
  EXPECT_NE(message.find("'pipe.bin' is a FIFO, not a regular file"), std::string::npos) << message;
}

TEST_F(SceneHostile, BufferUriNamingADeviceIsRefused) {
  // Absolute: refused as such; allowed outside, still not a regular file (/dev/zero never ends).
  std::string message = loadError("zero.gltf", test::quadGltf("/dev/zero"));
  EXPECT_NE(message.find("'/dev/zero' is an absolute path"), std::string::npos) << message;
  LoadOptions outside;
  outside.allowOutsideUris = true;
  message = loadError(path("zero.gltf").string(), outside);
  EXPECT_NE(message.find("'/dev/zero' is a character device, not a regular file"), std::string::npos) << message;
}

TEST_F(SceneHostile, BufferUrisLeavingTheSceneFolderAreRefused) {
  write("outside.bin", test::quadBin());
  for (const std::string uri : {"../../../../etc/passwd", "%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
                                "sub/../../outside.bin", "../outside.bin"}) {
    const std::string message = loadError(write("scene/up.gltf", test::quadGltf(uri).dump()));
    EXPECT_NE(message.find("resolves outside the scene's folder"), std::string::npos) << uri << ": " << message;
    // Nothing of the file read leaks into the message (it used to say "index 28525 >= ...").
    EXPECT_EQ(message.find("index"), std::string::npos) << message;
  }
}

TEST_F(SceneHostile, BufferOutsideTheFolderLoadsWithAllowOutsideUris) {
  write("shared/quad.bin", test::quadBin());
  const std::string scene = write("scenes/a/quad.gltf", test::quadGltf("../../shared/quad.bin").dump());
  EXPECT_NE(loadError(scene).find("resolves outside"), std::string::npos);
  LoadOptions options;
  options.allowOutsideUris = true;
  HangGuard guard;
  EXPECT_EQ(loadScene(scene, options).triangleCount(), 2u);
}

TEST_F(SceneHostile, SymbolicLinkOutOfTheFolderIsRefused) {
  write("elsewhere/quad.bin", test::quadBin());
  fs::create_directories(path("scene"));
  fs::create_symlink(path("elsewhere/quad.bin"), path("scene/quad.bin"));
  const std::string scene = write("scene/link.gltf", test::quadGltf("quad.bin").dump());
  EXPECT_NE(loadError(scene).find("'quad.bin' resolves outside the scene's folder"), std::string::npos);
  LoadOptions options;
  options.allowOutsideUris = true;
  EXPECT_EQ(loadScene(scene, options).triangleCount(), 2u);
}

TEST_F(SceneHostile, BufferFileLargerThanTheLimitIsRefused) {
  write("big.bin", std::string(4096, '\0'));
  json gltf = test::quadGltf("big.bin");
  gltf["buffers"][0]["byteLength"] = 4096;
  LoadOptions options;
  options.maxFileBytes = 1024;
  const std::string message = loadError(write("big.gltf", gltf.dump()), options);
  EXPECT_NE(message.find("'big.bin' is 4096 bytes, more than the limit of 1024"), std::string::npos) << message;
}

// A quad whose material's base colour uses image 0 with the given URI.
json texturedQuad(const std::string& imageUri) {
  json gltf = test::quadGltf();
  gltf["images"] = json::array({{{"uri", imageUri}}});
  gltf["textures"] = json::array({{{"source", 0}}});
  gltf["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  return gltf;
}

TEST_F(SceneHostile, ImageUrisOutsideTheFolderAreNotRead) {
  for (const std::string uri : {"/etc/passwd", "../../etc/shadow", "%2E%2E/%2E%2E/etc/shadow"}) {
    const Scene scene = load("scene/image.gltf", texturedQuad(uri));
    EXPECT_TRUE(scene.textures.empty()) << uri;
    EXPECT_TRUE(anyWarningHas(scene, "absolute path") || anyWarningHas(scene, "resolves outside the scene's folder"))
        << uri << ": " << joinedWarnings(scene);
  }
}

TEST_F(SceneHostile, ImageUriNamingAFifoOrADeviceDoesNotHang) {
  ASSERT_EQ(::mkfifo(path("pipe.png").c_str(), 0600), 0);
  Scene scene = load("fifo_image.gltf", texturedQuad("pipe.png"));
  EXPECT_TRUE(scene.textures.empty());
  EXPECT_TRUE(anyWarningHas(scene, "is a FIFO, not a regular file")) << joinedWarnings(scene);
  LoadOptions outside;
  outside.allowOutsideUris = true;
  scene = load("zero_image.gltf", texturedQuad("/dev/zero"), outside);
  EXPECT_TRUE(scene.textures.empty());
  EXPECT_TRUE(anyWarningHas(scene, "is a character device")) << joinedWarnings(scene);
}

// ---- Images ---------------------------------------------------------------------------------

// A PNG chunk: length, type, data, CRC-32 of type and data.
void pngChunk(std::vector<unsigned char>& png, const char* type, const std::vector<unsigned char>& data) {
  const uint32_t length = uint32_t(data.size());
  const unsigned char lengthBytes[4] = {uint8_t(length >> 24), uint8_t(length >> 16), uint8_t(length >> 8),
                                        uint8_t(length)};
  png.insert(png.end(), lengthBytes, lengthBytes + 4);
  std::vector<unsigned char> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  const uint32_t crc = uint32_t(crc32(0, body.data(), uInt(body.size())));
  const unsigned char crcBytes[4] = {uint8_t(crc >> 24), uint8_t(crc >> 16), uint8_t(crc >> 8), uint8_t(crc)};
  png.insert(png.end(), crcBytes, crcBytes + 4);
}

// An RGBA8 PNG of width x height whose IDAT holds `raw` (filter bytes included), zlib-compressed.
std::vector<unsigned char> pngWithRaw(uint32_t width, uint32_t height, const std::vector<unsigned char>& raw) {
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  std::vector<unsigned char> header = {uint8_t(width >> 24), uint8_t(width >> 16), uint8_t(width >> 8), uint8_t(width),
                                       uint8_t(height >> 24), uint8_t(height >> 16), uint8_t(height >> 8),
                                       uint8_t(height), 8, 6, 0, 0, 0};
  pngChunk(png, "IHDR", header);
  uLongf size = compressBound(uLong(raw.size()));
  std::vector<unsigned char> compressed(size);
  compress2(compressed.data(), &size, raw.data(), uLong(raw.size()), 9);
  compressed.resize(size);
  pngChunk(png, "IDAT", compressed);
  pngChunk(png, "IEND", {});
  return png;
}

TEST_F(SceneHostile, PngWhoseZlibStreamInflatesFarBeyondItsSizeHitsTheDecoderBudget) {
  // A 1 x 1 image (5 raw bytes) whose IDAT inflates to 64 MiB: stb would grow its buffer to fit.
  const std::vector<unsigned char> bomb = pngWithRaw(1, 1, std::vector<unsigned char>(size_t(64) << 20, 0));
  ASSERT_LT(bomb.size(), 100000u);
  DecodedImage8 image;
  std::string error;
  HangGuard guard;
  EXPECT_FALSE(decodeImageRgba8(bomb.data(), bomb.size(), ImageLimits{}, image, error));
  EXPECT_NE(error.find("memory limit"), std::string::npos) << error;
  // The same through the loader: a warning, the texture dropped.
  const Scene scene = load("bomb.gltf", texturedQuad(dataUri(bomb, "image/png")));
  EXPECT_TRUE(scene.textures.empty());
  EXPECT_TRUE(anyWarningHas(scene, "memory limit")) << joinedWarnings(scene);
}

TEST_F(SceneHostile, WellFormedPngDecodes) {
  std::vector<unsigned char> raw;  // 2 x 2 RGBA, filter 0 per row
  for (int y = 0; y < 2; ++y) {
    raw.push_back(0);
    for (int x = 0; x < 2; ++x) raw.insert(raw.end(), {uint8_t(100 * x), uint8_t(50 * y), 7, 255});
  }
  const std::vector<unsigned char> png = pngWithRaw(2, 2, raw);
  const Scene scene = load("good.gltf", texturedQuad(dataUri(png, "image/png")));
  ASSERT_EQ(scene.textures.size(), 1u) << joinedWarnings(scene);
  EXPECT_EQ(scene.textures[0].width, 2u);
  EXPECT_EQ(scene.textures[0].rgba8[4], 100);  // pixel (1, 0) red
  EXPECT_EQ(scene.textures[0].rgba8[9], 50);   // pixel (0, 1) green
}

// A baseline JPEG with only headers: SOI, a frame of width x height and one component, a scan
// header (libjpeg reports the size once it reaches one), EOI; no tables, no data.
std::vector<unsigned char> jpegHeader(uint16_t width, uint16_t height) {
  return {0xFF, 0xD8, 0xFF, 0xC0, 0x00, 0x0B, 0x08, uint8_t(height >> 8), uint8_t(height), uint8_t(width >> 8),
          uint8_t(width), 0x01, 0x01, 0x11, 0x00, 0xFF, 0xDA, 0x00, 0x08, 0x01, 0x01, 0x00, 0x00, 0x3F, 0x00,
          0xFF, 0xD9};
}

TEST_F(SceneHostile, JpegHeaderClaimingHugeDimensionsIsNotDecoded) {
  // The issue's file was 17 bytes claiming 16384 x 16384 (28 s and 3.2 GB in stb_image).
  const std::vector<unsigned char> huge = jpegHeader(16384, 16384);
  ASSERT_EQ(huge.size(), 27u);
  DecodedImage8 image;
  std::string error;
  HangGuard guard;
  EXPECT_FALSE(decodeImageRgba8(huge.data(), huge.size(), ImageLimits{}, image, error));
  EXPECT_NE(error.find("16384 x 16384 pixels exceed the limit of 67108864 pixels"), std::string::npos) << error;
  // Within the pixel limit, but not from 27 bytes.
  const std::vector<unsigned char> big = jpegHeader(4096, 4096);
  EXPECT_FALSE(decodeImageRgba8(big.data(), big.size(), ImageLimits{}, image, error));
  EXPECT_NE(error.find("4096 x 4096 pixels cannot come from 27 bytes of JPEG"), std::string::npos) << error;
  const Scene scene = load("jpeg.gltf", texturedQuad(dataUri(huge, "image/jpeg")));
  EXPECT_TRUE(scene.textures.empty());
  EXPECT_TRUE(anyWarningHas(scene, "exceed the limit")) << joinedWarnings(scene);
}

TEST_F(SceneHostile, JpegDecodes) {
  // gradient_8x8.jpg (stb_image_write, quality 80): pixel i = (4 i, 255 - 4 i, 32 (i % 8)).
  const std::string bytes = [] {
    std::ifstream in(test::dataDir() / "hostile" / "gradient_8x8.jpg", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }();
  DecodedImage8 image;
  std::string error;
  ASSERT_TRUE(decodeImageRgba8(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), ImageLimits{},
                               image, error))
      << error;
  ASSERT_EQ(image.width, 8u);
  ASSERT_EQ(image.height, 8u);
  double worst = 0.0;
  for (int i = 0; i < 64; ++i) {
    const int expected[3] = {4 * i, 255 - 4 * i, 32 * (i % 8)};
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(image.rgba[size_t(4 * i + c)]) - expected[c]));
    EXPECT_EQ(image.rgba[size_t(4 * i + 3)], 255);
  }
  // Lossy at quality 80 with 2x2 chroma subsampling: within 48 of 255 on this sharp pattern.
  EXPECT_LT(worst, 48.0);
}

TEST_F(SceneHostile, JpegHuffmanTableWithMoreThan256CodesIsRefused) {
  // stb_image 2.27 wrote the code lengths of such a table into a 257-entry array (found by
  // fuzz/fuzz_scene.cpp); JPEG now goes through libjpeg-turbo, which refuses the table.
  std::vector<unsigned char> jpeg = {0xFF, 0xD8, 0xFF, 0xC4, 0x01, 0x14, 0x00, 255, 2};
  jpeg.resize(jpeg.size() + 14, 0);   // counts of code lengths 3..16
  jpeg.resize(jpeg.size() + 257, 1);  // the symbols
  const std::vector<unsigned char> frame = jpegHeader(8, 8);
  jpeg.insert(jpeg.end(), frame.begin() + 2, frame.end());
  DecodedImage8 image;
  std::string error;
  EXPECT_FALSE(decodeImageRgba8(jpeg.data(), jpeg.size(), ImageLimits{}, image, error));
  EXPECT_EQ(error, "corrupt JPEG (Bogus Huffman table definition)");
  // The fuzzer's reproducers for stb (one table too large, one truncated inside its table,
  // one whose entropy data made stb shift by 32): an error or an image, never a sanitizer report.
  for (const char* file : {"fuzz_jpeg_dht_257_codes.jpg", "fuzz_jpeg_dht_truncated.jpg", "fuzz_jpeg_shift_32.jpg"}) {
    const std::string bytes = [&] {
      std::ifstream in(test::dataDir() / "hostile" / file, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }();
    ASSERT_FALSE(bytes.empty()) << file;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    if (!decodeImageRgba8(data, bytes.size(), ImageLimits{}, image, error)) {
      EXPECT_EQ(error.rfind("corrupt JPEG (", 0), 0u) << file << ": " << error;
    }
  }
}

TEST_F(SceneHostile, PngWithAnEmptyFirstIdatChunkIsRefusedBeforeStbCopiesIntoNull) {
  // stb_image 2.27 memcpys an empty first IDAT into its not yet allocated buffer (null):
  // undefined behaviour, found by fuzz/fuzz_scene.cpp after 1.42 million runs.
  const std::string bytes = [] {
    std::ifstream in(test::dataDir() / "hostile" / "fuzz_png_empty_first_idat.png", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }();
  ASSERT_FALSE(bytes.empty());
  DecodedImage8 image;
  std::string error;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  EXPECT_FALSE(decodeImageRgba8(data, bytes.size(), ImageLimits{}, image, error));
  EXPECT_EQ(error, "corrupt PNG (empty IDAT chunk before the image data)");
  // An empty IDAT after the data is harmless and still decodes.
  std::vector<unsigned char> raw = {0, 10, 20, 30, 255};  // 1 x 1 RGBA, filter 0
  std::vector<unsigned char> png = pngWithRaw(1, 1, raw);
  std::vector<unsigned char> empty;
  pngChunk(empty, "IDAT", {});
  png.insert(png.end() - 12, empty.begin(), empty.end());  // before IEND
  ASSERT_TRUE(decodeImageRgba8(png.data(), png.size(), ImageLimits{}, image, error)) << error;
  EXPECT_EQ(image.rgba, (std::vector<uint8_t>{10, 20, 30, 255}));
}

TEST_F(SceneHostile, OnlyPngAndJpegAreDecodedWhateverTheMimeTypeSays) {
  const std::string truncatedHdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 8\n\x02\x02\x00\x08\x85";
  const std::vector<std::string> others = {
      truncatedHdr,                                   // the decoder that looped forever
      "P6\n4 4\n255\n",                               // PPM header without pixels
      "GIF89a\x01\x00\x01\x00\x00\x00\x00;",          // GIF
      "BM\x3a\x00\x00\x00\x00\x00\x00\x00\x36\x00",   // BMP
      "8BPS\x00\x01\x00\x00\x00\x00\x00\x00\x00\x03",  // PSD
  };
  for (const std::string& bytes : others) {
    const std::vector<unsigned char> data(bytes.begin(), bytes.end());
    const Scene scene = load("other.gltf", texturedQuad(dataUri(data, "image/png")));
    EXPECT_TRUE(scene.textures.empty()) << bytes.substr(0, 6);
    EXPECT_TRUE(anyWarningHas(scene, "not a PNG or JPEG image")) << joinedWarnings(scene);
    write("other.hdr", bytes);  // and as an external file
    const Scene external = load("external.gltf", texturedQuad("other.hdr"));
    EXPECT_TRUE(external.textures.empty());
    EXPECT_TRUE(anyWarningHas(external, "not a PNG or JPEG image")) << joinedWarnings(external);
  }
}

// ---- Floats ---------------------------------------------------------------------------------

TEST_F(SceneHostile, LightIntensityOverflowingAFloatIsRefused) {
  json gltf = test::quadGltf();
  gltf["extensionsUsed"] = {"KHR_lights_punctual"};
  gltf["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "point"}, {"intensity", 1e300}}});
  gltf["nodes"].push_back({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  gltf["scenes"][0]["nodes"] = {0, 1};
  std::string message = loadError("intensity.gltf", gltf);
  EXPECT_NE(message.find("light 0 has a negative or non-finite intensity"), std::string::npos) << message;

  gltf["extensions"]["KHR_lights_punctual"]["lights"][0] = {
      {"type", "point"}, {"intensity", 1e30}, {"color", {1e30, 1, 1}}};
  message = loadError("color_times_intensity.gltf", gltf);
  EXPECT_NE(message.find("light 0: colour times intensity"), std::string::npos) << message;
}

TEST_F(SceneHostile, EmissiveStrengthOverflowingAFloatIsRefused) {
  json gltf = test::quadGltf();
  gltf["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  gltf["materials"][0]["emissiveFactor"] = {1, 1, 1};
  gltf["materials"][0]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = 1e300;
  std::string message = loadError("strength.gltf", gltf);
  EXPECT_NE(message.find("material 0 has an invalid emissiveStrength"), std::string::npos) << message;

  gltf["materials"][0]["emissiveFactor"] = {3e38, 1, 1};
  gltf["materials"][0]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = 10.0;
  message = loadError("product.gltf", gltf);
  EXPECT_NE(message.find("material 0: emissiveFactor times emissiveStrength overflows a float"), std::string::npos)
      << message;
}

TEST_F(SceneHostile, FinitePositionsThatOverflowInWorldSpaceAreRefused) {
  std::vector<unsigned char> bin;
  const float positions[12] = {-3e38f, -3e38f, 0, 3e38f, -3e38f, 0, 3e38f, 3e38f, 0, -3e38f, 3e38f, 0};
  for (float v : positions) appendPod(bin, v);
  for (uint16_t i : {0, 1, 2, 0, 2, 3}) appendPod(bin, i);
  json gltf = test::quadGltf();
  gltf["buffers"][0]["uri"] = dataUri(bin);
  gltf["nodes"][0]["scale"] = {10, 10, 10};
  const std::string message = loadError("huge.gltf", gltf);
  EXPECT_NE(message.find("world-space extent is not finite"), std::string::npos) << message;
}

TEST(SceneHostileMorton, ExtremeAndNanCentroidsSortWithoutUndefinedConversions) {
  // Corners near the float limits overflow a float centroid sum and the box extent; a NaN
  // (only possible in a Scene built in code) must not reach a float-to-integer conversion.
  Scene scene;
  Primitive primitive;
  const float big = std::numeric_limits<float>::max();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const glm::vec3 corners[] = {{-big, -big, -big}, {big, -big, big},  {big, big, -big}, {0, 0, 0},
                               {1, 2, 3},         {-big, big, big},   {nan, 0, 0},      {big, big, big},
                               {-big, -big, big}};
  for (const glm::vec3& corner : corners) {
    Vertex vertex{};
    vertex.position = corner;
    primitive.vertices.push_back(vertex);
  }
  for (uint32_t i = 0; i < 9; ++i) primitive.indices.push_back(i);
  scene.meshes.push_back({"mesh", {primitive}});
  sortTrianglesMorton(scene);
  std::vector<uint32_t> sorted = scene.meshes[0].primitives[0].indices;
  // The same three triangles, each with its corners in order.
  std::vector<uint32_t> firstCorners;
  for (size_t t = 0; t < 3; ++t) {
    EXPECT_EQ(sorted[3 * t + 1], sorted[3 * t] + 1);
    EXPECT_EQ(sorted[3 * t + 2], sorted[3 * t] + 2);
    firstCorners.push_back(sorted[3 * t]);
  }
  std::sort(firstCorners.begin(), firstCorners.end());
  EXPECT_EQ(firstCorners, (std::vector<uint32_t>{0, 3, 6}));
}

// ---- Amplification --------------------------------------------------------------------------

TEST_F(SceneHostile, ManyPrimitivesReusingOneAccessorHitTheGeometryBudget) {
  // 3 positions and 30000 one-byte indices; 300 primitives un-index them (no normals) into
  // 30000 vertices each: 52 bytes of geometry per byte of file, 300 times over.
  std::vector<unsigned char> bin;
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (float v : positions) appendPod(bin, v);
  for (int i = 0; i < 30000; ++i) bin.push_back(uint8_t(i % 3));
  json gltf = test::quadGltf();
  gltf["buffers"][0] = {{"byteLength", bin.size()}, {"uri", dataUri(bin)}};
  gltf["bufferViews"] = json::parse(R"([{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                                        {"buffer": 0, "byteOffset": 36, "byteLength": 30000}])");
  gltf["accessors"] = json::parse(R"([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                                      {"bufferView": 1, "componentType": 5121, "count": 30000, "type": "SCALAR"}])");
  json primitives = json::array();
  for (int i = 0; i < 300; ++i) primitives.push_back({{"attributes", {{"POSITION", 0}}}, {"indices", 1}});
  gltf["meshes"][0]["primitives"] = primitives;
  const std::string message = loadError("reuse.gltf", gltf);
  EXPECT_NE(message.find("the geometry grows past"), std::string::npos) << message;
}

TEST_F(SceneHostile, OneEmissiveMeshInstancedManyTimesHitsTheGeometryBudget) {
  // 10000 emissive triangles (an external 360 kB buffer) on 300 nodes: 3 million emissive
  // triangles of ~90 bytes, beyond 64 MiB + 256 x the input.
  std::vector<unsigned char> bin;
  for (int t = 0; t < 10000; ++t) {
    const float x = float(t);
    const float triangle[9] = {x, 0, 0, x + 1, 0, 0, x, 1, 0};
    for (float v : triangle) appendPod(bin, v);
  }
  write("emitters.bin", bin);
  json gltf = test::quadGltf("emitters.bin");
  gltf["buffers"][0]["byteLength"] = bin.size();
  gltf["bufferViews"] = json::parse(R"([{"buffer": 0, "byteOffset": 0, "byteLength": 360000}])");
  gltf["accessors"] = json::parse(R"([{"bufferView": 0, "componentType": 5126, "count": 30000, "type": "VEC3"}])");
  gltf["meshes"][0]["primitives"][0].erase("indices");
  gltf["materials"][0]["emissiveFactor"] = {1, 1, 1};
  gltf["nodes"] = json::array();
  gltf["scenes"][0]["nodes"] = json::array();
  for (int n = 0; n < 300; ++n) {
    gltf["nodes"].push_back({{"mesh", 0}});
    gltf["scenes"][0]["nodes"].push_back(n);
  }
  const std::string message = loadError("instanced.gltf", gltf);
  EXPECT_NE(message.find("3000000 emissive triangles over all instances"), std::string::npos) << message;
}

// ---- The fuzz seeds of tests/data/hostile load as they should ---------------------------------

TEST(SceneHostileSeeds, TexturedGlbAndSparseLightsCameraSeedsLoad) {
  const fs::path dir = test::dataDir() / "hostile";
  const Scene textured = loadScene((dir / "textured.glb").string());
  // Base colour and emissive use the same texture, both as sRGB: one scene texture.
  ASSERT_EQ(textured.textures.size(), 1u) << joinedWarnings(textured);
  EXPECT_EQ(textured.textures[0].width, 8u);
  EXPECT_EQ(textured.emissiveTriangles.size(), 2u);
  LoadOptions unsorted;
  unsorted.sortTriangles = false;
  const Scene sparse = loadScene((dir / "sparse_lights_camera.gltf").string(), unsorted);
  EXPECT_EQ(sparse.punctualLights.size(), 2u);
  EXPECT_EQ(sparse.cameras.size(), 1u);
  // No normals: un-indexed; the sparse value moved vertex 1 (the second corner of triangle 0).
  EXPECT_EQ(sparse.meshes[0].primitives[0].vertices[1].position, glm::vec3(0.5f, 0.5f, 0.25f));
  EXPECT_FLOAT_EQ(sparse.materials[0].emissiveStrength, 4.0f);
}

// ---- From memory (the fuzz target's entry point) --------------------------------------------

TEST_F(SceneHostile, LoadFromMemoryResolvesUrisInTheGivenFolderOnly) {
  write("quad.bin", test::quadBin());
  const std::string text = test::quadGltf("quad.bin").dump();
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  const Scene scene = loadGltfFromMemory(bytes, text.size(), "memory.gltf", m_dir.string());
  EXPECT_EQ(scene.triangleCount(), 2u);
  EXPECT_EQ(scene.source, "memory.gltf");
  try {
    loadGltfFromMemory(bytes, text.size(), "memory.gltf", path("empty").string());
    FAIL() << "loaded without its buffer";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("memory.gltf: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace restir::scene
