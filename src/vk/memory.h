// GPU memory by category: every vk::Buffer and vk::Image adds its allocation to the category that
// is current on its Context when it is made (a MemoryScope sets it) and removes it when freed, so
// `restir bench` can report what the scene, its acceleration structures and each frame resource
// hold, and the peak.
#pragma once

#include <array>
#include <cstdint>

namespace restir::vk {

enum class MemoryCategory : uint32_t {
  SceneGeometry,           // vertices, indices, materials, geometry and instance records, textures
  AccelerationStructures,  // BLAS, TLAS and their build scratch
  Lights,                  // light records, alias table, emitter lookup
  GBuffer,                 // the G-buffer targets (both frames) and frame constants
  FrameImages,             // lighting, direct and indirect images, accumulation, AOV images
  Reservoirs,              // ReSTIR reservoirs and light tiles
  Denoiser,                // bilateral and SVGF images
  Other,                   // staging, readback, timers, anything unscoped
  Count,
};
const char* memoryCategoryName(MemoryCategory c);

struct MemoryTracker {
  std::array<uint64_t, size_t(MemoryCategory::Count)> current{};  // bytes held now, per category
  std::array<uint64_t, size_t(MemoryCategory::Count)> peak{};     // the most held at once, per category
  uint64_t total = 0;      // bytes held now
  uint64_t peakTotal = 0;  // the most held at once
  MemoryCategory scope = MemoryCategory::Other;  // where new allocations go

  void add(MemoryCategory c, uint64_t bytes) {
    current[size_t(c)] += bytes;
    if (current[size_t(c)] > peak[size_t(c)]) peak[size_t(c)] = current[size_t(c)];
    total += bytes;
    if (total > peakTotal) peakTotal = total;
  }
  void remove(MemoryCategory c, uint64_t bytes) {
    current[size_t(c)] -= bytes;
    total -= bytes;
  }
};

}  // namespace restir::vk
