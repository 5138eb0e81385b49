// PNG/JPEG decoding with signature, size and allocation limits (see image_decode.h), on top of
// stb_image (built for PNG and JPEG only, in third_party_impl.cpp).
#include "core/image_decode.h"

#include <algorithm>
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

// The marker segments of a JPEG, checked where stb_image 2.27 (Debian's) trusts them: a DHT
// (Huffman table) segment whose 16 code-length counts add up to more than 256 makes
// stbi__build_huffman write past its 257-entry size table (found by fuzz/fuzz_scene.cpp).
// Entropy-coded data after each SOS is skipped to the next marker (progressive files define
// tables between scans). Returns "" or the reason. Truncation is left to stb, which reads zeros
// past the end.
std::string jpegSegmentError(const unsigned char* bytes, size_t size) {
  size_t pos = 2;  // after SOI
  while (pos + 1 < size) {
    if (bytes[pos] != 0xFF) {  // stb skips bytes between segments up to the next 0xFF; so do we
      ++pos;
      continue;
    }
    while (pos + 1 < size && bytes[pos + 1] == 0xFF) ++pos;  // fill bytes
    if (pos + 1 >= size) break;
    const uint8_t marker = bytes[pos + 1];
    pos += 2;
    if (marker == 0xD9) break;                                          // EOI
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no length
    if (pos + 2 > size) break;
    const size_t length = size_t(bytes[pos]) << 8 | bytes[pos + 1];
    if (length < 2) return "corrupt JPEG (segment length below 2)";
    const size_t end = std::min(size, pos + length);
    if (marker == 0xC4) {
      // As stb reads them: tables up to the segment's length, bytes past the file as zeros.
      size_t table = pos + 2;
      while (table < end) {
        size_t codes = 0;
        for (size_t i = 1; i <= 16; ++i) codes += table + i < size ? bytes[table + i] : 0;
        if (codes > 256) return fmt::format("corrupt JPEG (Huffman table of {} codes, at most 256)", codes);
        table += 17 + codes;
      }
    }
    pos = end;
    if (marker == 0xDA) {  // SOS: entropy-coded data up to the next marker that is not a restart
      while (pos + 1 < size &&
             !(bytes[pos] == 0xFF && bytes[pos + 1] != 0x00 && !(bytes[pos + 1] >= 0xD0 && bytes[pos + 1] <= 0xD7)))
        ++pos;
    }
  }
  return {};
}

// The chunks of a PNG, checked where stb_image 2.27 trusts them: an empty IDAT chunk before
// any image data makes it memcpy zero bytes to a null pointer, undefined behaviour (found by
// fuzz/fuzz_scene.cpp). Returns "" or the reason; anything else is left to stb.
std::string pngChunkError(const unsigned char* bytes, size_t size) {
  size_t pos = 8;  // after the signature
  bool imageData = false;
  while (pos + 8 <= size) {
    const size_t length = size_t(bytes[pos]) << 24 | size_t(bytes[pos + 1]) << 16 | size_t(bytes[pos + 2]) << 8 |
                          bytes[pos + 3];
    const unsigned char* type = bytes + pos + 4;
    if (std::memcmp(type, "IEND", 4) == 0) break;
    if (std::memcmp(type, "IDAT", 4) == 0) {
      if (length == 0 && !imageData) return "corrupt PNG (empty IDAT chunk before the image data)";
      imageData = true;
    }
    if (length > size - pos - 8) break;  // truncated: stb reports it
    pos += 12 + length;                  // length, type, data, CRC
  }
  return {};
}

// Checks the header's dimensions against the limits; stb reads only the header here.
bool checkHeader(const unsigned char* bytes, size_t size, ImageFormat format, const ImageLimits& limits,
                 uint32_t& width, uint32_t& height, std::string& error) {
  if (size > size_t(INT_MAX)) {
    error = fmt::format("{} bytes is more than the decoder takes", size);
    return false;
  }
  error = format == ImageFormat::Jpeg ? jpegSegmentError(bytes, size) : pngChunkError(bytes, size);
  if (!error.empty()) return false;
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
