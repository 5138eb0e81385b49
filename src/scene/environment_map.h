// HDR environment maps on the CPU: loading an equirectangular map of linear radiance (.hdr or
// .exr), validating it, and building once what the GPU reads (texels, alias table, info). The
// convention and the sampling maths are shaders/shared/environment.h; docs/environment.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "shared/alias_table.h"
#include "shared/environment.h"

namespace restir::scene {

// Largest map accepted (texels): 16k x 8k is the largest equirectangular size in common use.
inline constexpr uint32_t kMaxEnvironmentWidth = 16384;
inline constexpr uint32_t kMaxEnvironmentHeight = 8192;

// A decoded image of RGB floats, row 0 at the top (what the loaders return).
struct RgbImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::vec3> texels;  // width * height, row-major
};

// One importance sample of the environment.
struct EnvironmentSample {
  glm::vec3 direction{0.0f};  // world space, unit, pointing away from the receiver
  glm::vec2 uv{0.0f};         // map coordinates of the direction (what a reservoir would keep)
  glm::vec3 radiance{0.0f};   // intensity x the bilinearly filtered map in `direction`
  float pdf = 0.0f;           // solid-angle density (1/sr) it was drawn with; 0 for a black map
  uint32_t texel = 0;         // the texel drawn
};

class EnvironmentMap {
 public:
  // Takes a map of linear radiance (row 0 = zenith) and builds the alias table. Throws
  // restir::Error naming `name` if a dimension is 0 or past the limits, the texel count is not
  // width * height, or a value is NaN, infinite or negative.
  EnvironmentMap(uint32_t width, uint32_t height, std::vector<glm::vec3> texels, const std::string& name);

  uint32_t width() const { return m_width; }
  uint32_t height() const { return m_height; }
  const std::string& name() const { return m_name; }
  // Stored radiance (before intensity), width * height, row-major, row 0 = zenith (fp32: see
  // docs/environment.md for why not fp16).
  const std::vector<glm::vec3>& texels() const { return m_texels; }
  // One entry per texel; entry i's pdf is texel i's selection probability. Empty for a black map.
  const std::vector<shared::AliasEntry>& aliasTable() const { return m_aliasTable; }
  // (1 / 4 pi) x the integral of the filtered stored radiance over the sphere (before intensity).
  glm::vec3 averageRadiance() const { return m_averageRadiance; }
  // True when every texel is zero: nothing to sample, no power.
  bool black() const { return m_aliasTable.empty(); }

  float rotationDegrees() const { return m_rotationDegrees; }
  float intensity() const { return m_intensity; }
  // Neither changes the tables: the distribution turns with the map and does not depend on scale.
  void setRotationDegrees(float degrees) { m_rotationDegrees = degrees; }
  void setIntensity(float intensity) { m_intensity = intensity; }

  // The shader-side description (dimensions, rotation, intensity, average radiance).
  shared::EnvironmentMapInfo info() const;

  // intensity x bilinearly filtered radiance arriving from world direction `direction`.
  glm::vec3 radiance(glm::vec3 direction) const;
  // A direction drawn from the alias table: uBucket picks the bucket (environmentAliasBucket),
  // uAlias decides between the bucket's texel and its alias, uTexel places the direction in the
  // texel. All three are uniform in [0,1).
  EnvironmentSample sample(glm::vec2 uBucket, float uAlias, glm::vec2 uTexel) const;
  // The solid-angle density sample() draws `direction` with (1/sr).
  float pdf(glm::vec3 direction) const;

  // Bytes the GPU copy takes: texels as RGBA32F (RGB32F has no filtering support on most
  // devices) and the alias table.
  size_t gpuBytes() const;

 private:
  uint32_t m_width = 0;
  uint32_t m_height = 0;
  std::string m_name;
  std::vector<glm::vec3> m_texels;
  std::vector<shared::AliasEntry> m_aliasTable;
  glm::vec3 m_averageRadiance{0.0f};
  float m_rotationDegrees = 0.0f;
  float m_intensity = 1.0f;
};

// Reads `path` by its extension: .hdr (Radiance RGBE) or .exr (OpenEXR). Throws restir::Error
// with a one-line message naming the file: exit code 2 for another extension, 1 for a file that
// cannot be read, is malformed or truncated, is larger than kMaxEnvironmentWidth x
// kMaxEnvironmentHeight, or holds NaN or infinite values. Negative values in an EXR (colour
// conversions leave a few) are set to 0 with one warning.
EnvironmentMap loadEnvironmentMap(const std::string& path);

// Decodes the bytes of a Radiance .hdr file (header, then flat, old-style run-length or
// adaptive run-length scanlines), in a loop bounded by the byte count: truncated or malformed
// data is an Error naming `name`, never a hang. RGBE to float as Radiance's reader does:
// (m + 1/2) 2^(e - 136), e = 0 black. Only the standard orientation "-Y height +X width" and
// FORMAT=32-bit_rle_rgbe (or no FORMAT line) are accepted.
RgbImage decodeRadianceHdr(const std::vector<uint8_t>& bytes, const std::string& name);

}  // namespace restir::scene
