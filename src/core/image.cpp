// PNG and EXR reading and writing for ImageF: stb_image_write and tinyexr encode into memory,
// core/safe_file writes the bytes (checked, atomically); PNG decoding goes through
// core/image_decode, EXR decoding through core/exr_reader.cpp. Used by the headless renderer,
// `restir compare` and the image tests.
#include "core/image.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <stb_image_write.h>
#include <tinyexr.h>

#include "core/error.h"
#include "core/image_decode.h"
#include "core/safe_file.h"

namespace restir {
namespace {

namespace fs = std::filesystem;

// "out/x.png: cannot write (No such file or directory)"
[[noreturn]] void fail(const std::string& path, const std::string& what, int exitCode = 1) {
  throw Error(path + ": " + what, exitCode);
}

// Encoded images larger than this are refused before they are read: a 16384 x 16384 RGBA
// float image (what restir writes at most) is 4 GiB.
constexpr uint64_t kMaxImageFileBytes = uint64_t(5) << 30;

// Reads a whole image file or throws "<path>: cannot open (<reason>)".
std::vector<unsigned char> readImageFile(const std::string& path) {
  std::vector<unsigned char> bytes;
  std::string why;
  if (!readRegularFile(path, kMaxImageFileBytes, bytes, why)) fail(path, "cannot open (" + why + ")");
  return bytes;
}

// stb_image_write's output callback: appends to a byte vector.
void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

// NaN and negative values become 0.
float clamp01(float v) { return v > 0.0f ? std::min(v, 1.0f) : 0.0f; }

uint8_t quantize8(float v) { return uint8_t(clamp01(v) * 255.0f + 0.5f); }

bool isOpaque(const ImageF& image) {
  for (size_t i = 3; i < image.rgba.size(); i += 4)
    if (image.rgba[i] != 1.0f) return false;
  return true;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// tinyexr allocates its messages; take ownership of one.
std::string takeExrError(const char* message) {
  if (!message) return {};
  std::string text = message;
  FreeEXRErrorMessage(message);
  return text;
}

}  // namespace

float srgbToLinear(float v) {
  const double x = v;
  return float(x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
}

float linearToSrgb(float v) {
  const double x = v;
  return float(x <= 0.0031308 ? x * 12.92 : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055);
}

float acesFilmic(float x) {
  constexpr float kA = 2.51f, kB = 0.03f, kC = 2.43f, kD = 0.59f, kE = 0.14f;
  return clamp01(x * (kA * x + kB) / (x * (kC * x + kD) + kE));
}

void writePng(const std::string& path, const ImageF& image, const PngOptions& options) {
  if (image.width == 0 || image.height == 0) fail(path, "cannot write an empty image");
  const float scale = std::exp2(options.exposure);
  // Alpha is coverage, not light: clamped, never tone-mapped or encoded.
  const int channels = isOpaque(image) ? 3 : 4;
  const size_t pixelCount = size_t(image.width) * image.height;
  std::vector<uint8_t> bytes(pixelCount * size_t(channels));
  for (size_t i = 0; i < pixelCount; ++i) {
    const float* src = &image.rgba[i * 4];
    uint8_t* dst = &bytes[i * size_t(channels)];
    for (int c = 0; c < 3; ++c) {
      float v = src[c] * scale;
      v = options.toneMap == ToneMap::Aces ? acesFilmic(v) : clamp01(v);
      if (options.srgbEncode) v = linearToSrgb(v);
      dst[c] = quantize8(v);
    }
    if (channels == 4) dst[3] = quantize8(src[3]);
  }
  std::vector<unsigned char> encoded;
  if (!stbi_write_png_to_func(&appendBytes, &encoded, int(image.width), int(image.height), channels, bytes.data(),
                              int(image.width) * channels))
    fail(path, "cannot encode the PNG (out of memory)");
  writeFileAtomic(path, encoded.data(), encoded.size());
}

void writeExr(const std::string& path, const ImageF& image) {
  if (image.width == 0 || image.height == 0) fail(path, "cannot write an empty image");
  // What tinyexr's SaveEXR writes: float32 channels A, B, G, R (alphabetical, as EXR wants),
  // ZIP-compressed, uncompressed when both sides are below 16 pixels.
  const size_t pixelCount = size_t(image.width) * image.height;
  std::vector<float> planes[4];  // A, B, G, R
  for (int p = 0; p < 4; ++p) {
    planes[p].resize(pixelCount);
    const int channel = 3 - p;
    for (size_t i = 0; i < pixelCount; ++i) planes[p][i] = image.rgba[i * 4 + size_t(channel)];
  }
  float* planePointers[4] = {planes[0].data(), planes[1].data(), planes[2].data(), planes[3].data()};
  EXRImage exrImage;
  InitEXRImage(&exrImage);
  exrImage.num_channels = 4;
  exrImage.images = reinterpret_cast<unsigned char**>(planePointers);
  exrImage.width = int(image.width);
  exrImage.height = int(image.height);
  EXRHeader header;
  InitEXRHeader(&header);
  header.compression_type =
      image.width < 16 && image.height < 16 ? TINYEXR_COMPRESSIONTYPE_NONE : TINYEXR_COMPRESSIONTYPE_ZIP;
  EXRChannelInfo channels[4] = {};
  int pixelTypes[4], requestedTypes[4];
  const char* names[4] = {"A", "B", "G", "R"};
  for (int c = 0; c < 4; ++c) {
    std::strcpy(channels[c].name, names[c]);
    pixelTypes[c] = TINYEXR_PIXELTYPE_FLOAT;
    requestedTypes[c] = TINYEXR_PIXELTYPE_FLOAT;
  }
  header.num_channels = 4;
  header.channels = channels;
  header.pixel_types = pixelTypes;
  header.requested_pixel_types = requestedTypes;
  unsigned char* memory = nullptr;
  const char* message = nullptr;
  const size_t size = SaveEXRImageToMemory(&exrImage, &header, &memory, &message);
  const std::unique_ptr<unsigned char, decltype(&std::free)> owned(memory, &std::free);
  if (size == 0 || !memory) fail(path, "cannot encode the EXR (" + takeExrError(message) + ")");
  writeFileAtomic(path, memory, size);
}

ImageF readExr(const std::string& path) {
  const std::vector<unsigned char> bytes = readImageFile(path);
  return decodeExr(bytes.data(), bytes.size(), path);
}

ImageF readPng(const std::string& path) {
  const std::vector<unsigned char> bytes = readImageFile(path);
  DecodedImage16 decoded;
  std::string why;
  if (!decodePngRgba16(bytes.data(), bytes.size(), ImageLimits{}, decoded, why))
    fail(path, "cannot decode image (" + why + ")");
  ImageF image{decoded.width, decoded.height};
  for (size_t i = 0; i < image.rgba.size(); ++i) {
    // 16-bit values are exact for 8-bit files too (v * 257 / 65535 == v / 255).
    const float v = float(decoded.rgba[i]) / 65535.0f;
    image.rgba[i] = i % 4 == 3 ? v : srgbToLinear(v);
  }
  return image;
}

void requireFinite(const ImageF& image, const std::string& path) {
  for (size_t i = 0; i < image.rgba.size(); ++i) {
    if (!std::isfinite(image.rgba[i])) {
      const size_t pixel = i / 4;
      fail(path, fmt::format("pixel ({}, {}) is not finite ({})", pixel % image.width, pixel / image.width,
                             std::isnan(image.rgba[i]) ? "NaN" : "infinite"));
    }
  }
}

void writeImage(const std::string& path, const ImageF& image, const PngOptions& options) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") {
    writePng(path, image, options);
  } else if (ext == ".exr") {
    writeExr(path, image);
  } else {
    const std::string what =
        ext.empty() ? "no file extension" : "unsupported image format '" + ext + "'";
    fail(path, what + " (use .png or .exr)", /* exitCode = */ 2);
  }
}

}  // namespace restir
