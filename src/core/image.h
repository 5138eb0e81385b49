// Float images on the CPU and their files: PNG (tone-mapped sRGB, 8-bit) and EXR (linear float).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace restir {

// A linear RGBA float image, row 0 at the top.
struct ImageF {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<float> rgba;  // width * height * 4

  ImageF() = default;
  ImageF(uint32_t w, uint32_t h) : width(w), height(h), rgba(size_t(w) * h * 4, 0.0f) {}
  float* at(uint32_t x, uint32_t y) { return &rgba[(size_t(y) * width + x) * 4]; }
  const float* at(uint32_t x, uint32_t y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

enum class ToneMap {
  None,  // clamp to [0,1] then sRGB encode (AOVs, data)
  Aces,  // exposure, then the ACES filmic fit (Narkowicz 2015), then sRGB encode (beauty)
};

struct PngOptions {
  float exposure = 0.0f;  // stops: values are multiplied by 2^exposure before tone mapping
  ToneMap toneMap = ToneMap::Aces;
  bool srgbEncode = true;  // false: write the clamped values as they are (data AOVs)
};

// Throw restir::Error with a one-line message naming the file on failure. The writers write a
// temporary file beside the target and rename it (core/safe_file.h): a failed write (full disk,
// file-size limit) leaves no partial file. The readers open regular files only.
void writePng(const std::string& path, const ImageF& image, const PngOptions& options = {});
void writeExr(const std::string& path, const ImageF& image);  // RGBA float32
// Single-part scan-line EXR (NONE, ZIPS or ZIP; UINT, HALF or FLOAT channels), the kind
// writeExr and tinyexr's SaveEXR write: R, G, B and A by name (a missing colour channel is 0,
// a missing A is 1), or one channel / Y as grey. Anything else is refused with its reason.
ImageF readExr(const std::string& path);
ImageF readPng(const std::string& path);  // decoded to linear [0,1] (sRGB decode)

// The largest width and height readExr accepts (restir renders at most 16384 x 16384).
constexpr uint32_t kMaxExrSide = 16384;
// readExr's decoder on bytes in memory (the fuzz target uses it); errors read "<name>: <problem>".
ImageF decodeExr(const unsigned char* bytes, size_t size, const std::string& name,
                 uint32_t maxDimension = kMaxExrSide);

// Throws restir::Error("<path>: pixel (x, y) is not finite (NaN or infinite)") for the first
// non-finite channel value, e.g. before comparing against a reference.
void requireFinite(const ImageF& image, const std::string& path);
// Write by extension: .png or .exr; anything else is an Error (exit code 2).
void writeImage(const std::string& path, const ImageF& image, const PngOptions& options = {});

// sRGB transfer functions (IEC 61966-2-1), exact piecewise form. srgbToLinear decodes an
// encoded value in [0,1]; linearToSrgb is the OETF for linear values in [0,1].
float srgbToLinear(float v);
float linearToSrgb(float v);

// The ACES filmic fit of Narkowicz 2015, x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14),
// clamped to [0,1]: 0 -> 0, monotonic, reaches 1 at x = 7.24. Used by ToneMap::Aces.
float acesFilmic(float x);

}  // namespace restir
