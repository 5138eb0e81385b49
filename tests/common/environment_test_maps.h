// Test environment maps (sky gradient, ground, sun disc) as texel arrays in the convention of
// shaders/shared/environment.h, and their files: .hdr through stb_image_write, .exr through
// core/image's writeExr. Used by the environment tests (unit now, GPU later).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <stb_image_write.h>

#include "core/image.h"
#include "shared/environment.h"

namespace restir::test {

// Radiance by map direction (unrotated frame, +Y up): a sky between `horizon` and `zenith`
// above the horizon (mixed by sqrt(y)), `ground` below it, and a disc of half-angle
// sunAngularRadius (radians) around sunDirection whose radiance sunRadiance is added on top.
struct SkyWithSun {
  glm::vec3 zenith{0.2f, 0.35f, 0.8f};
  glm::vec3 horizon{0.7f, 0.8f, 1.0f};
  glm::vec3 ground{0.15f, 0.12f, 0.1f};
  glm::vec3 sunDirection{0.0f, 1.0f, 0.0f};  // unit
  float sunAngularRadius = 0.0f;
  glm::vec3 sunRadiance{0.0f};

  glm::vec3 operator()(glm::vec3 d) const {
    glm::vec3 sky = d.y >= 0.0f ? glm::mix(horizon, zenith, std::sqrt(d.y)) : ground;
    if (glm::dot(d, sunDirection) >= std::cos(sunAngularRadius)) sky += sunRadiance;
    return sky;
  }
};

// The mean of f over each texel: subsamples x subsamples points at the centres of an even
// grid in the texel's uv square (so a disc edge on a row boundary is resolved exactly).
template <typename F>
std::vector<glm::vec3> rasterizeMap(uint32_t width, uint32_t height, const F& f, int subsamples = 4) {
  std::vector<glm::vec3> texels(size_t(width) * height);
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      glm::vec3 sum(0.0f);
      for (int j = 0; j < subsamples; ++j) {
        for (int i = 0; i < subsamples; ++i) {
          const glm::vec2 uv((float(x) + (float(i) + 0.5f) / float(subsamples)) / float(width),
                             (float(y) + (float(j) + 0.5f) / float(subsamples)) / float(height));
          sum += f(shared::environmentMapDirectionFromUv(uv));
        }
      }
      texels[size_t(y) * width + x] = sum / float(subsamples * subsamples);
    }
  }
  return texels;
}

// Constant sky plus a disc at the zenith whose radius is exactly `discRows` rows, so the map
// represents it without partial texels: rows [0, discRows) hold sky + sun, the rest sky. The
// disc's half-angle is discRows pi / height.
inline std::vector<glm::vec3> zenithDiscMap(uint32_t width, uint32_t height, glm::vec3 sky, glm::vec3 sun,
                                            uint32_t discRows) {
  std::vector<glm::vec3> texels(size_t(width) * height, sky);
  for (uint32_t y = 0; y < discRows && y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) texels[size_t(y) * width + x] = sky + sun;
  return texels;
}

// Writes texels as a Radiance .hdr (stb_image_write: adaptive run-length scanlines for widths 8
// to 32767, flat pixels otherwise). Throws std::runtime_error on failure.
inline void writeHdrFile(const std::string& path, uint32_t width, uint32_t height,
                         const std::vector<glm::vec3>& texels) {
  if (!stbi_write_hdr(path.c_str(), int(width), int(height), 3, &texels[0].x))
    throw std::runtime_error(path + ": cannot write");
}

// Writes texels as an RGBA float32 OpenEXR (alpha 1).
inline void writeExrFile(const std::string& path, uint32_t width, uint32_t height,
                         const std::vector<glm::vec3>& texels) {
  ImageF image(width, height);
  for (size_t i = 0; i < texels.size(); ++i) {
    image.rgba[i * 4 + 0] = texels[i].x;
    image.rgba[i * 4 + 1] = texels[i].y;
    image.rgba[i * 4 + 2] = texels[i].z;
    image.rgba[i * 4 + 3] = 1.0f;
  }
  writeExr(path, image);
}

}  // namespace restir::test
