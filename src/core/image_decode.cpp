// PNG/JPEG decoding with signature, size and allocation limits (see image_decode.h), on top of
// stb_image (built for PNG and JPEG only, in third_party_impl.cpp).
#include "core/image_decode.h"

#include <climits>
#include <cstring>
#include <memory>

#include <fmt/format.h>
#include <stb_image.h>

#include "core/stb_budget.h"

namespace restir {
namespace {

const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};

const char* formatName(ImageFormat format) { return format == ImageFormat::Png ? "PNG" : "JPEG"; }

// Checks the header's dimensions against the limits; stb reads only the header here.
bool checkHeader(const unsigned char* bytes, size_t size, ImageFormat format, const ImageLimits& limits,
                 uint32_t& width, uint32_t& height, std::string& error) {
  if (size > size_t(INT_MAX)) {
    error = fmt::format("{} bytes is more than the decoder takes", size);
    return false;
  }
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, int(size), &w, &h, &channels)) {
    const char* reason = stbi_failure_reason();
    error = fmt::format("corrupt {} ({})", formatName(format), reason ? reason : "unreadable header");
    return false;
  }
  if (w <= 0 || h <= 0) {
    error = fmt::format("{} of {} x {} pixels", formatName(format), w, h);
    return false;
  }
  width = uint32_t(w);
  height = uint32_t(h);
  const uint64_t pixels = uint64_t(width) * height;
  if (width > limits.maxDimension || height > limits.maxDimension) {
    error = fmt::format("{} x {} pixels exceed the {} limit per side", width, height, limits.maxDimension);
    return false;
  }
  if (pixels > limits.maxPixels) {
    error = fmt::format("{} x {} pixels exceed the limit of {} pixels", width, height, limits.maxPixels);
    return false;
  }
  if (pixels / limits.maxPixelsPerByte > size) {
    error = fmt::format("{} x {} pixels cannot come from {} bytes of {} (truncated, or a decompression bomb)",
                        width, height, size, formatName(format));
    return false;
  }
  return true;
}

// What stb may hold while decoding w x h pixels: its inflate/coefficient buffers, the decoded
// image and its RGBA conversion (at most ~24 bytes a pixel for 16-bit RGBA PNG), plus the
// compressed data it copies.
size_t decodeBudget(uint32_t width, uint32_t height, size_t encodedBytes) {
  return size_t(width) * height * 32 + encodedBytes * 2 + (size_t(1) << 20);
}

std::string stbError(ImageFormat format) {
  const char* reason = stbi_failure_reason();
  if (reason && std::strcmp(reason, "outofmem") == 0)
    return fmt::format("corrupt {} (the decoder's memory limit was reached: a decompression bomb?)", formatName(format));
  return fmt::format("corrupt {} ({})", formatName(format), reason ? reason : "cannot decode");
}

}  // namespace

ImageFormat sniffImageFormat(const unsigned char* bytes, size_t size) {
  if (size >= sizeof(kPngSignature) && std::memcmp(bytes, kPngSignature, sizeof(kPngSignature)) == 0)
    return ImageFormat::Png;
  if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) return ImageFormat::Jpeg;
  return ImageFormat::Unknown;
}

bool decodeImageRgba8(const unsigned char* bytes, size_t size, const ImageLimits& limits, DecodedImage8& image,
                      std::string& error) {
  const ImageFormat format = sniffImageFormat(bytes, size);
  if (format == ImageFormat::Unknown) {
    error = "not a PNG or JPEG image";
    return false;
  }
  uint32_t width = 0, height = 0;
  if (!checkHeader(bytes, size, format, limits, width, height, error)) return false;
  const StbAllocationBudget budget(decodeBudget(width, height, size));
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (!pixels) {
    error = stbError(format);
    return false;
  }
  const std::unique_ptr<stbi_uc, decltype(&stbi_image_free)> owned(pixels, &stbi_image_free);
  if (uint32_t(w) != width || uint32_t(h) != height) {
    error = fmt::format("corrupt {} (size changed while decoding)", formatName(format));
    return false;
  }
  image.width = width;
  image.height = height;
  image.rgba.assign(pixels, pixels + size_t(width) * height * 4);
  return true;
}

bool decodePngRgba16(const unsigned char* bytes, size_t size, const ImageLimits& limits, DecodedImage16& image,
                     std::string& error) {
  if (sniffImageFormat(bytes, size) != ImageFormat::Png) {
    error = "not a PNG image";
    return false;
  }
  uint32_t width = 0, height = 0;
  if (!checkHeader(bytes, size, ImageFormat::Png, limits, width, height, error)) return false;
  const StbAllocationBudget budget(decodeBudget(width, height, size));
  int w = 0, h = 0, channels = 0;
  stbi_us* pixels = stbi_load_16_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (!pixels) {
    error = stbError(ImageFormat::Png);
    return false;
  }
  const std::unique_ptr<stbi_us, decltype(&stbi_image_free)> owned(pixels, &stbi_image_free);
  if (uint32_t(w) != width || uint32_t(h) != height) {
    error = "corrupt PNG (size changed while decoding)";
    return false;
  }
  image.width = width;
  image.height = height;
  image.rgba.assign(pixels, pixels + size_t(width) * height * 4);
  return true;
}

}  // namespace restir
