// OpenEXR reading for untrusted files (`restir compare`, the tests): the subset restir writes
// (tinyexr's SaveEXR and writeExr) and nothing more, parsed and bounds-checked here before
// anything is allocated: one part of scan lines (no tiles, no deep data), NONE, ZIPS or ZIP
// compression, UINT/HALF/FLOAT channels without subsampling. Every offset, size and
// coordinate is checked against the file, and a chunk may inflate at most as far as zlib can
// (1032-fold), so memory stays proportional to the file. Declared in core/image.h.
#include <bit>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <zlib.h>

#include "core/error.h"
#include "core/image.h"

namespace restir {
namespace {

// Compression methods of the OpenEXR file format (the `compression` attribute).
constexpr uint8_t kCompressionNone = 0;
constexpr uint8_t kCompressionZips = 2;  // zlib, one scan line per chunk
constexpr uint8_t kCompressionZip = 3;   // zlib, 16 scan lines per chunk
const char* const kCompressionNames[] = {"NONE", "RLE", "ZIPS", "ZIP", "PIZ", "PXR24", "B44", "B44A", "DWAA", "DWAB"};

// Version-field flags (bits 8..31 of the second 32-bit word).
constexpr uint32_t kTiledFlag = 0x200;
constexpr uint32_t kLongNamesFlag = 0x400;
constexpr uint32_t kDeepFlag = 0x800;
constexpr uint32_t kMultipartFlag = 0x1000;

// deflate's largest expansion: 258 bytes from 2 bits, ~1032 : 1.
constexpr uint64_t kMaxInflateRatio = 1032;

// Reads little-endian values from a byte range; every read is bounds-checked.
class Cursor {
 public:
  Cursor(const unsigned char* bytes, size_t size) : m_bytes(bytes), m_size(size) {}
  size_t position() const { return m_pos; }
  size_t remaining() const { return m_size - m_pos; }
  bool skip(size_t n) {
    if (n > remaining()) return false;
    m_pos += n;
    return true;
  }
  bool u8(uint8_t& v) {
    if (remaining() < 1) return false;
    v = m_bytes[m_pos++];
    return true;
  }
  bool i32(int32_t& v) {
    uint32_t u;
    if (!u32(u)) return false;
    v = std::bit_cast<int32_t>(u);
    return true;
  }
  bool u32(uint32_t& v) {
    if (remaining() < 4) return false;
    v = uint32_t(m_bytes[m_pos]) | uint32_t(m_bytes[m_pos + 1]) << 8 | uint32_t(m_bytes[m_pos + 2]) << 16 |
        uint32_t(m_bytes[m_pos + 3]) << 24;
    m_pos += 4;
    return true;
  }
  bool u64(uint64_t& v) {
    uint32_t lo, hi;
    if (!u32(lo) || !u32(hi)) return false;
    v = uint64_t(lo) | uint64_t(hi) << 32;
    return true;
  }
  // A NUL-terminated string of at most maxLength characters.
  bool string(std::string& s, size_t maxLength) {
    const size_t limit = std::min(remaining(), maxLength + 1);
    const void* nul = std::memchr(m_bytes + m_pos, 0, limit);
    if (!nul) return false;
    const size_t length = size_t(static_cast<const unsigned char*>(nul) - (m_bytes + m_pos));
    s.assign(reinterpret_cast<const char*>(m_bytes + m_pos), length);
    m_pos += length + 1;
    return true;
  }
  // The next n bytes as they are (OpenEXR "string" attributes carry no NUL).
  bool raw(std::string& s, size_t n) {
    if (n > remaining()) return false;
    s.assign(reinterpret_cast<const char*>(m_bytes + m_pos), n);
    m_pos += n;
    return true;
  }
  Cursor sub(size_t n) const { return Cursor(m_bytes + m_pos, n); }

 private:
  const unsigned char* m_bytes;
  size_t m_size;
  size_t m_pos = 0;
};

struct Channel {
  std::string name;
  int32_t type = 0;  // 0 UINT, 1 HALF, 2 FLOAT
  size_t bytes() const { return type == 1 ? 2 : 4; }
};

struct Header {
  std::vector<Channel> channels;
  int compression = -1;
  bool hasDataWindow = false;
  int32_t xMin = 0, yMin = 0, xMax = 0, yMax = 0;
};

struct Chunk {
  const unsigned char* data;
  size_t size;
  uint32_t firstLine;  // row of the image (0 = top)
  uint32_t lines;
};

// An EXR half (IEEE 754 binary16) to float, exactly: subnormals, infinities and NaNs included.
float halfToFloat(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000u) << 16;
  uint32_t exponent = (h >> 10) & 0x1Fu;
  uint32_t mantissa = h & 0x3FFu;
  uint32_t bits;
  if (exponent == 0) {
    if (mantissa == 0) {
      bits = sign;
    } else {  // subnormal: shift the mantissa up until its leading 1 is the implicit bit
      exponent = 127 - 15 + 1;
      while ((mantissa & 0x400u) == 0) {
        mantissa <<= 1;
        --exponent;
      }
      bits = sign | exponent << 23 | (mantissa & 0x3FFu) << 13;
    }
  } else if (exponent == 31) {
    bits = sign | 0x7F800000u | mantissa << 13;
  } else {
    bits = sign | (exponent + 127 - 15) << 23 | mantissa << 13;
  }
  return std::bit_cast<float>(bits);
}

class ExrDecoder {
 public:
  ExrDecoder(const unsigned char* bytes, size_t size, const std::string& name, uint32_t maxDimension)
      : m_bytes(bytes), m_size(size), m_name(name), m_maxDimension(maxDimension) {}

  ImageF decode() {
    Cursor cursor(m_bytes, m_size);
    uint32_t magic = 0, version = 0;
    if (!cursor.u32(magic) || magic != 20000630u) fail("not an OpenEXR file");
    if (!cursor.u32(version)) fail("not an OpenEXR file");
    if ((version & 0xFFu) != 2) fail(fmt::format("unsupported OpenEXR version {}", version & 0xFFu));
    if (version & kMultipartFlag) fail("multi-part OpenEXR files are not supported");
    if (version & kDeepFlag) fail("deep OpenEXR files are not supported");
    if (version & kTiledFlag) fail("tiled OpenEXR files are not supported (restir reads scan-line files)");
    if (version & ~(0xFFu | kLongNamesFlag)) fail(fmt::format("unknown OpenEXR version flags 0x{:x}", version));
    const size_t maxName = (version & kLongNamesFlag) ? 255 : 31;

    const Header header = parseHeader(cursor, maxName);
    const uint64_t width = uint64_t(int64_t(header.xMax) - int64_t(header.xMin) + 1);
    const uint64_t height = uint64_t(int64_t(header.yMax) - int64_t(header.yMin) + 1);
    if (int64_t(header.xMax) < int64_t(header.xMin) || int64_t(header.yMax) < int64_t(header.yMin))
      fail("empty dataWindow");
    if (width > m_maxDimension || height > m_maxDimension)
      fail(fmt::format("dataWindow of {} x {} pixels exceeds the {} limit per side", width, height, m_maxDimension));
    size_t bytesPerPixel = 0;
    for (const Channel& channel : header.channels) bytesPerPixel += channel.bytes();
    const uint32_t linesPerChunk = header.compression == kCompressionZip ? 16u : 1u;
    const size_t chunkCount = size_t((height + linesPerChunk - 1) / linesPerChunk);

    // The offset table, then every chunk's header, before anything is allocated.
    if (chunkCount > cursor.remaining() / 8)
      fail(fmt::format("{} chunk offsets do not fit in the file", chunkCount));
    std::vector<uint64_t> offsets(chunkCount);
    for (uint64_t& offset : offsets) cursor.u64(offset);
    const size_t tableEnd = cursor.position();
    std::vector<Chunk> chunks(chunkCount);
    std::vector<bool> seen(chunkCount, false);
    const size_t rowBytes = size_t(width) * bytesPerPixel;
    for (size_t i = 0; i < chunkCount; ++i) {
      const uint64_t offset = offsets[i];
      if (offset < tableEnd || offset > m_size || m_size - offset < 8)
        fail(fmt::format("chunk offset {} is outside the file ({} bytes)", offset, m_size));
      Cursor chunk(m_bytes + offset, m_size - size_t(offset));
      int32_t y = 0, dataSize = 0;
      chunk.i32(y);
      chunk.i32(dataSize);
      const int64_t row = int64_t(y) - int64_t(header.yMin);
      if (row < 0 || uint64_t(row) >= height || row % linesPerChunk != 0)
        fail(fmt::format("chunk {} starts at scan line {}, outside the dataWindow or off its chunk grid", i, y));
      const size_t index = size_t(row / linesPerChunk);
      if (seen[index]) fail(fmt::format("scan line {} is stored twice", y));
      seen[index] = true;
      if (dataSize < 0 || size_t(dataSize) > chunk.remaining())
        fail(fmt::format("chunk {} of {} bytes runs past the end of the file", i, dataSize));
      const uint32_t lines = uint32_t(std::min<uint64_t>(linesPerChunk, height - uint64_t(row)));
      const size_t expected = rowBytes * lines;
      const size_t stored = size_t(dataSize);
      if (stored > expected || (stored < expected && header.compression == kCompressionNone))
        fail(fmt::format("chunk {} holds {} bytes, its {} scan line(s) need {}", i, stored, lines, expected));
      if (stored < expected && expected > stored * kMaxInflateRatio + 64)
        fail(fmt::format("chunk {} cannot inflate from {} to {} bytes", i, stored, expected));
      chunks[index] = Chunk{m_bytes + offset + 8, stored, uint32_t(row), lines};
    }

    const int r = findChannel(header, "R"), g = findChannel(header, "G"), b = findChannel(header, "B");
    const int a = findChannel(header, "A"), luminance = findChannel(header, "Y");
    int grey = -1;  // one channel for R, G and B
    if (r < 0 && g < 0 && b < 0) {
      if (luminance >= 0) {
        grey = luminance;
      } else if (header.channels.size() == 1) {
        grey = 0;  // tinyexr's SaveEXR names a single channel "A"
      } else {
        fail("no R, G, B or Y channel");
      }
    }
    // Per channel: where its samples go in RGBA (-1: not read). A channel used as grey fills
    // R, G and B; alpha comes from "A" only when there is colour besides it.
    std::vector<int> target(header.channels.size(), -1);
    if (grey >= 0) target[size_t(grey)] = 4;
    if (r >= 0) target[size_t(r)] = 0;
    if (g >= 0) target[size_t(g)] = 1;
    if (b >= 0) target[size_t(b)] = 2;
    if (a >= 0 && a != grey) target[size_t(a)] = 3;

    ImageF image{uint32_t(width), uint32_t(height)};
    if (a < 0 || a == grey)
      for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 1.0f;
    std::vector<unsigned char> inflated, reordered;
    for (const Chunk& chunk : chunks) {
      const size_t expected = rowBytes * chunk.lines;
      const unsigned char* raw = chunk.data;
      if (chunk.size < expected) {
        inflate(chunk, expected, inflated, reordered);
        raw = reordered.data();
      }
      for (uint32_t line = 0; line < chunk.lines; ++line) {
        float* rowOut = image.at(0, chunk.firstLine + line);
        const unsigned char* in = raw + size_t(line) * rowBytes;
        for (size_t c = 0; c < header.channels.size(); ++c) {
          const Channel& channel = header.channels[c];
          if (target[c] >= 0) storeSamples(in, channel.type, size_t(width), target[c], rowOut);
          in += size_t(width) * channel.bytes();
        }
      }
    }
    return image;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw Error(m_name + ": " + what); }

  Header parseHeader(Cursor& cursor, size_t maxName) const {
    Header header;
    bool hasChannels = false;
    while (true) {
      std::string name, type;
      if (!cursor.string(name, maxName)) fail("truncated or malformed header");
      if (name.empty()) break;
      int32_t size = 0;
      if (!cursor.string(type, maxName) || !cursor.i32(size)) fail("truncated or malformed header");
      if (size < 0 || size_t(size) > cursor.remaining())
        fail(fmt::format("header attribute '{}' of {} bytes runs past the end of the file", name, size));
      Cursor value = cursor.sub(size_t(size));
      cursor.skip(size_t(size));
      if (name == "channels") {
        if (type != "chlist") fail("attribute 'channels' is not a chlist");
        parseChannels(value, maxName, header);
        hasChannels = true;
      } else if (name == "compression") {
        uint8_t method = 0;
        if (type != "compression" || !value.u8(method)) fail("malformed 'compression' attribute");
        if (method != kCompressionNone && method != kCompressionZips && method != kCompressionZip)
          fail(fmt::format("compression {} is not supported (restir reads NONE, ZIPS and ZIP)",
                           method < std::size(kCompressionNames) ? kCompressionNames[method]
                                                                 : std::to_string(method).c_str()));
        header.compression = method;
      } else if (name == "dataWindow") {
        if (type != "box2i" || !value.i32(header.xMin) || !value.i32(header.yMin) || !value.i32(header.xMax) ||
            !value.i32(header.yMax))
          fail("malformed 'dataWindow' attribute");
        header.hasDataWindow = true;
      } else if (name == "tiles") {
        fail("tiled OpenEXR files are not supported (restir reads scan-line files)");
      } else if (name == "type") {
        std::string partType;
        if (!value.raw(partType, size_t(size)) || partType != "scanlineimage")
          fail("only scan-line images are supported (type '" + partType.substr(0, 32) + "')");
      }
    }
    if (!hasChannels || header.channels.empty()) fail("no channels");
    if (header.compression < 0) fail("no 'compression' attribute");
    if (!header.hasDataWindow) fail("no 'dataWindow' attribute");
    return header;
  }

  void parseChannels(Cursor& value, size_t maxName, Header& header) const {
    while (true) {
      std::string name;
      if (!value.string(name, maxName)) fail("malformed channel list");
      if (name.empty()) return;
      int32_t type = 0, xSampling = 0, ySampling = 0;
      if (!value.i32(type) || !value.skip(4) || !value.i32(xSampling) || !value.i32(ySampling))
        fail("malformed channel list");
      if (type < 0 || type > 2) fail(fmt::format("channel '{}' has unknown pixel type {}", name, type));
      if (xSampling != 1 || ySampling != 1) fail(fmt::format("channel '{}' is subsampled (not supported)", name));
      if (header.channels.size() >= 1024) fail("more than 1024 channels");
      header.channels.push_back(Channel{name, type});
    }
  }

  static int findChannel(const Header& header, const char* name) {
    for (size_t i = 0; i < header.channels.size(); ++i)
      if (header.channels[i].name == name) return int(i);
    return -1;
  }

  // zlib, then OpenEXR's byte predictor and the interleave of the two halves undone.
  void inflate(const Chunk& chunk, size_t expected, std::vector<unsigned char>& inflated,
               std::vector<unsigned char>& reordered) const {
    inflated.resize(expected);
    uLongf length = uLongf(expected);
    const int result = uncompress(inflated.data(), &length, chunk.data, uLong(chunk.size));
    if (result != Z_OK || length != expected)
      fail(fmt::format("corrupt ZIP data in the chunk at scan line {}", chunk.firstLine));
    for (size_t i = 1; i < expected; ++i) inflated[i] = static_cast<unsigned char>(inflated[i - 1] + inflated[i] - 128);
    reordered.resize(expected);
    const size_t half = (expected + 1) / 2;
    for (size_t i = 0; i < expected; ++i) reordered[i] = i % 2 == 0 ? inflated[i / 2] : inflated[half + i / 2];
  }

  // One channel's `width` samples into component `component` of an RGBA row (4: R, G and B).
  static void storeSamples(const unsigned char* in, int32_t type, size_t width, int component, float* rowOut) {
    for (size_t x = 0; x < width; ++x) {
      float value;
      if (type == 1) {
        value = halfToFloat(uint16_t(in[2 * x] | in[2 * x + 1] << 8));
      } else {
        const uint32_t bits = uint32_t(in[4 * x]) | uint32_t(in[4 * x + 1]) << 8 | uint32_t(in[4 * x + 2]) << 16 |
                              uint32_t(in[4 * x + 3]) << 24;
        value = type == 2 ? std::bit_cast<float>(bits) : float(bits);
      }
      float* pixel = rowOut + 4 * x;
      if (component == 4) {
        pixel[0] = pixel[1] = pixel[2] = value;
      } else {
        pixel[component] = value;
      }
    }
  }

  const unsigned char* m_bytes;
  size_t m_size;
  std::string m_name;
  uint32_t m_maxDimension;
};

}  // namespace

ImageF decodeExr(const unsigned char* bytes, size_t size, const std::string& name, uint32_t maxDimension) {
  return ExrDecoder(bytes, size, name, maxDimension).decode();
}

}  // namespace restir
