// Decoding of untrusted PNG and JPEG bytes (glTF textures, readPng). The format is taken from
// the signature, never from a file name or mimeType, and only PNG (stb_image) and JPEG
// (libjpeg-turbo) are decoded, what glTF allows; the dimensions are checked against ImageLimits
// before any pixel is decoded, and the decoders' memory is capped (StbAllocationBudget, libjpeg's
// max_memory_to_use), so a bomb fails in milliseconds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace restir {

enum class ImageFormat { Unknown, Png, Jpeg };

// PNG: the 8-byte signature 89 50 4E 47 0D 0A 1A 0A; JPEG: FF D8 FF (SOI and a marker).
ImageFormat sniffImageFormat(const unsigned char* bytes, size_t size);

struct ImageLimits {
  uint32_t maxDimension = 16384;      // width and height, pixels (the usual maxImageDimension2D)
  uint64_t maxPixels = 1ull << 26;    // width * height: 64 Mpx = 8192 x 8192, 256 MiB as RGBA8
  // width * height per encoded byte. Real files stay far below: deflate expands at most
  // 1032-fold and a 1-bit PNG packs 8 pixels a byte (~8300 px/byte); a JPEG needs at least a
  // bit per 8x8 block (512 px/byte). A 17-byte JPEG header claiming 16384 x 16384 is refused.
  uint64_t maxPixelsPerByte = 16384;
};

struct DecodedImage8 {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, row 0 at the top; grey replicated, alpha 255 if absent
};

struct DecodedImage16 {
  uint32_t width = 0, height = 0;
  std::vector<uint16_t> rgba;  // as DecodedImage8, 16 bits a channel (8-bit files scaled by 257)
};

// Decode PNG or JPEG to RGBA8 (16-bit PNG channels keep their high byte). False, with `error`
// a short reason ("not a PNG or JPEG image", "16385 x 1 pixels exceed the 16384 limit",
// "corrupt PNG: ..."), on failure.
bool decodeImageRgba8(const unsigned char* bytes, size_t size, const ImageLimits& limits, DecodedImage8& image,
                      std::string& error);
// PNG only, to RGBA16 (exact for 8- and 16-bit files).
bool decodePngRgba16(const unsigned char* bytes, size_t size, const ImageLimits& limits, DecodedImage16& image,
                     std::string& error);

}  // namespace restir
