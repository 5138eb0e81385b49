// Environment maps: the Radiance .hdr decoder, the EXR path (core/image's readExr), validation,
// and the alias table over texels that shaders/shared/environment.h samples.
#include "scene/environment_map.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <fmt/core.h>
#include <tinyexr.h>

#include "core/error.h"
#include "core/image.h"
#include "core/log.h"
#include "scene/light_list.h"
#include "shared/math_constants.h"

namespace restir::scene {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& name, const std::string& what, int exitCode = 1) {
  throw Error(name + ": " + what, exitCode);
}

// tinyexr's messages end in a newline (and may hold several lines): make them one line.
std::string oneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

void checkDimensions(const std::string& name, uint64_t width, uint64_t height) {
  if (width == 0 || height == 0) fail(name, fmt::format("empty image ({}x{})", width, height));
  if (width > kMaxEnvironmentWidth || height > kMaxEnvironmentHeight)
    fail(name, fmt::format("{}x{} texels is larger than the {}x{} an environment map may have", width, height,
                           kMaxEnvironmentWidth, kMaxEnvironmentHeight));
}

std::vector<uint8_t> readWholeFile(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(path, "cannot open (Is a directory)");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open") + (errno ? std::string(" (") + std::strerror(errno) + ")" : ""));
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(path, "cannot read");
  return bytes;
}

// ---- Radiance RGBE ---------------------------------------------------------------------------

// Header lines longer than this, or a header longer than kMaxHeaderBytes, are not Radiance files.
constexpr size_t kMaxHeaderLine = 4096;
constexpr size_t kMaxHeaderBytes = 65536;

// Reads the bytes of a Radiance file in order; every read is checked against the end.
class ByteReader {
 public:
  ByteReader(const std::vector<uint8_t>& bytes, const std::string& name) : m_bytes(bytes), m_name(name) {}
  size_t position() const { return m_pos; }
  bool atEnd() const { return m_pos >= m_bytes.size(); }
  // One header line without its '\n'; fails at the end of the data or past kMaxHeaderLine.
  std::string_view line() {
    const size_t start = m_pos;
    while (m_pos < m_bytes.size() && m_bytes[m_pos] != '\n') {
      if (m_pos - start >= kMaxHeaderLine) fail(m_name, "not a Radiance HDR file (header line too long)");
      ++m_pos;
    }
    if (m_pos >= m_bytes.size()) fail(m_name, "truncated header");
    const std::string_view text(reinterpret_cast<const char*>(m_bytes.data()) + start, m_pos - start);
    ++m_pos;
    if (m_pos > kMaxHeaderBytes) fail(m_name, "not a Radiance HDR file (header longer than 64 KiB)");
    return text;
  }
  // The next pixel-data byte; row and height name the scanline in the message if the data ends.
  uint8_t byte(uint32_t row, uint32_t height) {
    if (m_pos >= m_bytes.size())
      fail(m_name, fmt::format("truncated pixel data (scanline {} of {} incomplete at byte {})", row + 1, height,
                               m_bytes.size()));
    return m_bytes[m_pos++];
  }
  uint8_t peek() const { return m_bytes[m_pos]; }

 private:
  const std::vector<uint8_t>& m_bytes;
  const std::string& m_name;
  size_t m_pos = 0;
};

// A decimal dimension: 1 to 9 digits.
bool parseDimension(std::string_view token, uint64_t& value) {
  if (token.empty() || token.size() > 9) return false;
  value = 0;
  for (char c : token) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + uint64_t(c - '0');
  }
  return true;
}

std::vector<std::string_view> splitWhitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    const size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r') ++i;
    if (i > start) tokens.push_back(text.substr(start, i - start));
  }
  return tokens;
}

// Radiance's colr_color: (mantissa + 1/2) 2^(exponent - 136); exponent 0 is black.
glm::vec3 rgbeToFloat(const uint8_t rgbe[4]) {
  if (rgbe[3] == 0) return glm::vec3(0.0f);
  const float scale = std::ldexp(1.0f, int(rgbe[3]) - (128 + 8));
  return glm::vec3((float(rgbe[0]) + 0.5f) * scale, (float(rgbe[1]) + 0.5f) * scale, (float(rgbe[2]) + 0.5f) * scale);
}

// Flat RGBE pixels with Radiance's old run-length code: a pixel (1, 1, 1, n) repeats the previous
// pixel n << shift times, the shift growing by 8 for each consecutive run (Radiance's oldreadcolrs).
// `previous` is the last pixel decoded before this scanline, if any.
void readFlatScanline(ByteReader& in, uint8_t (*scan)[4], uint32_t width, const uint8_t* previous, uint32_t row,
                      uint32_t height, const std::string& name) {
  uint32_t x = 0;
  int shift = 0;
  while (x < width) {
    uint8_t p[4];
    for (uint8_t& c : p) c = in.byte(row, height);
    if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
      const uint8_t* source = x > 0 ? scan[x - 1] : previous;
      if (!source) fail(name, "run-length code before the first pixel");
      if (shift > 24) fail(name, fmt::format("run-length code too long in scanline {}", row + 1));
      const uint64_t count = uint64_t(p[3]) << shift;
      if (count > width - x) fail(name, fmt::format("run-length code past the end of scanline {}", row + 1));
      uint8_t value[4];
      std::memcpy(value, source, 4);
      for (uint64_t k = 0; k < count; ++k, ++x) std::memcpy(scan[x], value, 4);
      shift += 8;
    } else {
      std::memcpy(scan[x++], p, 4);
      shift = 0;
    }
  }
}

// One scanline in the adaptive run-length encoding (2, 2, width >> 8, width & 255, then the four
// components one after another, each as runs (count > 128: count - 128 copies of the next byte)
// and dumps (count <= 128 literal bytes)); falls back to flat pixels like Radiance's freadscan.
void readScanline(ByteReader& in, uint8_t (*scan)[4], uint32_t width, const uint8_t* previous, uint32_t row,
                  uint32_t height, const std::string& name) {
  if (width < 8 || width > 0x7fff || in.atEnd() || in.peek() != 2) {
    readFlatScanline(in, scan, width, previous, row, height, name);
    return;
  }
  uint8_t first[4];
  for (uint8_t& c : first) c = in.byte(row, height);
  if (first[1] != 2 || (first[2] & 0x80) != 0) {
    // A flat scanline whose first pixel starts with 2.
    std::memcpy(scan[0], first, 4);
    readFlatScanline(in, scan + 1, width - 1, scan[0], row, height, name);
    return;
  }
  const uint32_t encodedWidth = (uint32_t(first[2]) << 8) | first[3];
  if (encodedWidth != width)
    fail(name, fmt::format("scanline {} has length {}, expected {}", row + 1, encodedWidth, width));
  for (int c = 0; c < 4; ++c) {
    uint32_t x = 0;
    while (x < width) {  // every pass reads at least one byte, so this ends with the data
      uint32_t count = in.byte(row, height);
      if (count > 128) {
        count -= 128;
        if (count > width - x) fail(name, fmt::format("run past the end of scanline {}", row + 1));
        const uint8_t value = in.byte(row, height);
        for (uint32_t k = 0; k < count; ++k) scan[x++][c] = value;
      } else {
        if (count > width - x) fail(name, fmt::format("literal run past the end of scanline {}", row + 1));
        for (uint32_t k = 0; k < count; ++k) scan[x++][c] = in.byte(row, height);
      }
    }
  }
}

}  // namespace

RgbImage decodeRadianceHdr(const std::vector<uint8_t>& bytes, const std::string& name) {
  if (bytes.size() < 2 || bytes[0] != '#' || bytes[1] != '?')
    fail(name, "not a Radiance HDR file (no #? signature)");
  ByteReader in(bytes, name);
  in.line();  // "#?RADIANCE", "#?RGBE", or another program name
  for (;;) {
    const std::string_view line = in.line();
    if (line.empty()) break;
    constexpr std::string_view kFormat = "FORMAT=";
    if (line.substr(0, kFormat.size()) == kFormat) {
      std::string_view format = line.substr(kFormat.size());
      while (!format.empty() && (format.back() == ' ' || format.back() == '\r')) format.remove_suffix(1);
      if (format != "32-bit_rle_rgbe")
        fail(name, "unsupported pixel format '" + std::string(format) + "' (only 32-bit_rle_rgbe)");
    }
  }
  const std::string_view resolution = in.line();
  const auto tokens = splitWhitespace(resolution);
  uint64_t width = 0, height = 0;
  if (tokens.size() != 4 || !parseDimension(tokens[1], height) || !parseDimension(tokens[3], width))
    fail(name, "invalid resolution line '" + std::string(resolution.substr(0, 80)) + "'");
  if (tokens[0] != "-Y" || tokens[2] != "+X")
    fail(name, "unsupported orientation '" + std::string(resolution) + "' (only -Y height +X width)");
  checkDimensions(name, width, height);

  RgbImage image;
  image.width = uint32_t(width);
  image.height = uint32_t(height);
  image.texels.resize(size_t(width) * height);
  std::vector<uint8_t> rgbe(size_t(width) * height * 4);
  auto* pixels = reinterpret_cast<uint8_t(*)[4]>(rgbe.data());
  for (uint32_t y = 0; y < image.height; ++y) {
    uint8_t(*scan)[4] = pixels + size_t(y) * width;
    const uint8_t* previous = y > 0 ? scan[-1] : nullptr;
    readScanline(in, scan, image.width, previous, y, image.height, name);
  }
  for (size_t i = 0; i < image.texels.size(); ++i) image.texels[i] = rgbeToFloat(pixels[i]);
  return image;
}

namespace {

RgbImage loadHdr(const std::string& path) { return decodeRadianceHdr(readWholeFile(path), path); }

RgbImage loadExr(const std::string& path) {
  // The dimensions come from the header first, so a huge data window fails before any allocation.
  {
    std::error_code ec;
    if (fs::is_directory(path, ec)) fail(path, "cannot open (Is a directory)");
    if (std::FILE* file = std::fopen(path.c_str(), "rb")) {
      std::fclose(file);
    } else {
      fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
    }
    EXRVersion version;
    if (ParseEXRVersionFromFile(&version, path.c_str()) != TINYEXR_SUCCESS) fail(path, "not an OpenEXR file");
    if (version.multipart || version.non_image) fail(path, "multi-part and deep OpenEXR files are not supported");
    EXRHeader header;
    InitEXRHeader(&header);
    const char* message = nullptr;
    if (ParseEXRHeaderFromFile(&header, &version, path.c_str(), &message) != TINYEXR_SUCCESS) {
      const std::string detail = oneLine(message ? message : "unknown error");
      if (message) FreeEXRErrorMessage(message);
      FreeEXRHeader(&header);  // a header that failed late holds what was parsed (LeakSanitizer)
      fail(path, "invalid OpenEXR header (" + detail + ")");
    }
    const int64_t w = int64_t(header.data_window.max_x) - header.data_window.min_x + 1;
    const int64_t h = int64_t(header.data_window.max_y) - header.data_window.min_y + 1;
    FreeEXRHeader(&header);
    if (w <= 0 || h <= 0) fail(path, fmt::format("empty data window ({}x{})", w, h));
    checkDimensions(path, uint64_t(w), uint64_t(h));
  }
  ImageF rgba;
  try {
    rgba = readExr(path);
  } catch (const Error& e) {
    throw Error(oneLine(e.what()), e.exitCode());
  }
  RgbImage image;
  image.width = rgba.width;
  image.height = rgba.height;
  image.texels.resize(size_t(rgba.width) * rgba.height);
  for (size_t i = 0; i < image.texels.size(); ++i)
    image.texels[i] = glm::vec3(rgba.rgba[i * 4 + 0], rgba.rgba[i * 4 + 1], rgba.rgba[i * 4 + 2]);
  return image;
}

// The first texel with a NaN or infinite component, as "texel (x, y) = (r, g, b)", or "".
std::string firstNonFinite(const RgbImage& image) {
  for (size_t i = 0; i < image.texels.size(); ++i) {
    const glm::vec3 c = image.texels[i];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
      return fmt::format("texel ({}, {}) = ({}, {}, {})", i % image.width, i / image.width, c.x, c.y, c.z);
  }
  return {};
}

// Horizontal 1/8, 3/4, 1/8 filter of one row, wrapping: the mean over each texel of the
// bilinear interpolation along the row.
void filterRow(const float* in, float* out, uint32_t width) {
  for (uint32_t x = 0; x < width; ++x) {
    const float left = in[x == 0 ? width - 1 : x - 1];
    const float right = in[x + 1 == width ? 0 : x + 1];
    out[x] = 0.75f * in[x] + 0.125f * (left + right);
  }
}

}  // namespace

EnvironmentMap::EnvironmentMap(uint32_t width, uint32_t height, std::vector<glm::vec3> texels,
                               const std::string& name)
    : m_width(width), m_height(height), m_name(name), m_texels(std::move(texels)) {
  checkDimensions(name, width, height);
  if (m_texels.size() != size_t(width) * height)
    fail(name, fmt::format("{} texels for a {}x{} map", m_texels.size(), width, height));
  for (size_t i = 0; i < m_texels.size(); ++i) {
    const glm::vec3 c = m_texels[i];
    const bool finite = std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z);
    if (!finite || c.x < 0.0f || c.y < 0.0f || c.z < 0.0f)
      fail(name, fmt::format("texel ({}, {}) is ({}, {}, {}): radiance must be finite and non-negative", i % width,
                             i / width, c.x, c.y, c.z));
  }

  // Weight of texel (x, y): luminance of the bilinearly filtered map averaged over the texel
  // (the separable 1/8, 3/4, 1/8 filter, wrapping in u and clamped in v as the lookup is), times
  // the texel's solid angle. Positive wherever the filtered map is non-zero somewhere in the
  // texel, so every direction with radiance can be drawn.
  std::vector<float> weights(m_texels.size());
  std::vector<float> luminanceRow(width), above(width), centre(width), below(width);
  auto filteredRow = [&](uint32_t y, std::vector<float>& out) {
    const glm::vec3* row = &m_texels[size_t(y) * width];
    for (uint32_t x = 0; x < width; ++x) luminanceRow[x] = shared::luminance(row[x]);
    filterRow(luminanceRow.data(), out.data(), width);
  };
  filteredRow(0, centre);
  above = centre;
  for (uint32_t y = 0; y < height; ++y) {
    if (y + 1 < height) {
      filteredRow(y + 1, below);
    } else {
      below = centre;
    }
    const float solidAngle = shared::environmentTexelSolidAngle(width, height, y);
    for (uint32_t x = 0; x < width; ++x)
      weights[size_t(y) * width + x] = (0.75f * centre[x] + 0.125f * (above[x] + below[x])) * solidAngle;
    std::swap(above, centre);
    std::swap(centre, below);
  }
  m_aliasTable = buildAliasTable(weights);

  // The same filter on the row sums of RGB gives the integral of the filtered map.
  std::vector<glm::dvec3> rowSum(height, glm::dvec3(0.0));
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) rowSum[y] += glm::dvec3(m_texels[size_t(y) * width + x]);
  glm::dvec3 integral(0.0);
  for (uint32_t y = 0; y < height; ++y) {
    const glm::dvec3 up = rowSum[y == 0 ? 0 : y - 1];
    const glm::dvec3 down = rowSum[y + 1 == height ? y : y + 1];
    integral += (0.75 * rowSum[y] + 0.125 * (up + down)) * double(shared::environmentTexelSolidAngle(width, height, y));
  }
  m_averageRadiance = glm::vec3(integral / (4.0 * 3.14159265358979323846));
}

shared::EnvironmentMapInfo EnvironmentMap::info() const {
  shared::EnvironmentMapInfo e;
  e.averageRadiance = m_averageRadiance;
  e.intensity = m_intensity;
  e.width = m_width;
  e.height = m_height;
  const double radians = double(m_rotationDegrees) * (3.14159265358979323846 / 180.0);
  e.rotationCos = float(std::cos(radians));
  e.rotationSin = float(std::sin(radians));
  return e;
}

glm::vec3 EnvironmentMap::radiance(glm::vec3 direction) const {
  const shared::EnvironmentMapInfo e = info();
  const shared::EnvironmentBilinearTaps t = shared::environmentBilinearTaps(e, shared::environmentUvFromDirection(e, direction));
  return shared::environmentBilinearRadiance(e, t, m_texels[t.texel00], m_texels[t.texel10], m_texels[t.texel01],
                                             m_texels[t.texel11]);
}

EnvironmentSample EnvironmentMap::sample(glm::vec2 uBucket, float uAlias, glm::vec2 uTexel) const {
  EnvironmentSample s;
  if (black()) return s;
  const shared::EnvironmentMapInfo e = info();
  const uint32_t bucket = shared::environmentAliasBucket(e, uBucket);
  s.texel = shared::aliasResolve(bucket, m_aliasTable[bucket], uAlias);
  s.uv = shared::environmentUvInTexel(e, s.texel, uTexel);
  s.direction = shared::environmentDirectionFromUv(e, s.uv);
  s.pdf = shared::environmentPdfFromTexel(e, s.texel, m_aliasTable[s.texel].pdf);
  s.radiance = radiance(s.direction);
  return s;
}

float EnvironmentMap::pdf(glm::vec3 direction) const {
  if (black()) return 0.0f;
  const shared::EnvironmentMapInfo e = info();
  const uint32_t texel = shared::environmentTexelFromUv(e, shared::environmentUvFromDirection(e, direction));
  return shared::environmentPdfFromTexel(e, texel, m_aliasTable[texel].pdf);
}

size_t EnvironmentMap::gpuBytes() const {
  return m_texels.size() * 4 * sizeof(float) + m_aliasTable.size() * sizeof(shared::AliasEntry);
}

EnvironmentMap loadEnvironmentMap(const std::string& path) {
  const std::string ext = lowerExtension(path);
  RgbImage image;
  if (ext == ".hdr") {
    image = loadHdr(path);
  } else if (ext == ".exr") {
    image = loadExr(path);
  } else {
    fail(path, (ext.empty() ? std::string("no file extension") : "unsupported environment map format '" + ext + "'") +
                   " (use .hdr or .exr)",
         /* exitCode = */ 2);
  }
  if (const std::string bad = firstNonFinite(image); !bad.empty())
    fail(path, bad + ": radiance must be finite");
  size_t negative = 0;
  float lowest = 0.0f;
  for (glm::vec3& c : image.texels) {
    for (int k = 0; k < 3; ++k) {
      if (c[k] < 0.0f) {
        ++negative;
        lowest = std::min(lowest, c[k]);
        c[k] = 0.0f;
      }
    }
  }
  if (negative > 0) log::warn("{}: {} negative values (lowest {}) set to 0", path, negative, lowest);
  return EnvironmentMap(image.width, image.height, std::move(image.texels), path);
}

}  // namespace restir::scene
