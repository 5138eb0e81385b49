// The one translation unit that instantiates the header-only Debian packages restir uses:
// tinygltf (with its stb_image), stb_image_write and tinyexr (with zlib).
//
// stb_image is built for PNG only (JPEG goes through libjpeg-turbo, core/image_decode.cpp): its
// JPEG, HDR, PSD, PIC, PNM, GIF, TGA and BMP decoders are not compiled, so no input can reach
// them (the HDR decoder loops forever on a truncated RLE scanline). Its allocations are counted
// against StbAllocationBudget.
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "stb_budget.h"  // beside this file: restir_third_party has no include path of its own

namespace restir {
namespace {

// Bytes stb_image holds on this thread, and the most it may hold.
thread_local size_t t_stbHeld = 0;
thread_local size_t t_stbBudget = std::numeric_limits<size_t>::max();

// Each block carries its size in a 16-byte prefix (keeps malloc's alignment).
constexpr size_t kPrefix = 16;

void* stbMalloc(size_t size) {
  if (size > t_stbBudget || t_stbHeld > t_stbBudget - size) return nullptr;
  auto* base = static_cast<unsigned char*>(std::malloc(size + kPrefix));
  if (!base) return nullptr;
  *reinterpret_cast<size_t*>(base) = size;
  t_stbHeld += size;
  return base + kPrefix;
}

void stbFree(void* pointer) {
  if (!pointer) return;
  unsigned char* base = static_cast<unsigned char*>(pointer) - kPrefix;
  const size_t size = *reinterpret_cast<size_t*>(base);
  t_stbHeld = t_stbHeld >= size ? t_stbHeld - size : 0;
  std::free(base);
}

void* stbRealloc(void* pointer, size_t size) {
  if (!pointer) return stbMalloc(size);
  unsigned char* base = static_cast<unsigned char*>(pointer) - kPrefix;
  const size_t old = *reinterpret_cast<size_t*>(base);
  if (size > old && (size - old > t_stbBudget || t_stbHeld > t_stbBudget - (size - old))) return nullptr;
  auto* grown = static_cast<unsigned char*>(std::realloc(base, size + kPrefix));
  if (!grown) return nullptr;
  *reinterpret_cast<size_t*>(grown) = size;
  t_stbHeld = t_stbHeld - old + size;
  return grown + kPrefix;
}

}  // namespace

StbAllocationBudget::StbAllocationBudget(size_t bytes) : m_previous(t_stbBudget) { t_stbBudget = bytes; }
StbAllocationBudget::~StbAllocationBudget() { t_stbBudget = m_previous; }

}  // namespace restir

#define STBI_MALLOC(size) ::restir::stbMalloc(size)
#define STBI_REALLOC(pointer, size) ::restir::stbRealloc(pointer, size)
#define STBI_FREE(pointer) ::restir::stbFree(pointer)
#define STBI_ONLY_PNG

#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#define TINYEXR_IMPLEMENTATION
#define TINYEXR_USE_MINIZ 0
#define TINYEXR_USE_THREAD 1
#include <zlib.h>
#include <tinyexr.h>
