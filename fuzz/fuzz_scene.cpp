// libFuzzer target for everything restir reads from untrusted files: the glTF loader (text and
// GLB, from memory; external URIs resolve only inside tests/data/gltf, read-only), and, chosen by
// the input's first bytes, the PNG/JPEG decoder, the EXR reader and the camera-path reader.
// restir::Error is the expected outcome of bad input; anything else that escapes, and every
// ASan/UBSan report, is a finding. Built by the sanitizer build (cmake/sanitize.cmake).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "core/image_decode.h"
#include "scene/camera_path.h"
#include "scene/loader.h"

namespace {

// Small limits keep each execution fast; they are checked the same way as the defaults.
restir::scene::LoadOptions fuzzOptions() {
  restir::scene::LoadOptions options;
  options.maxFileBytes = 1 << 20;
  options.maxImageFileBytes = 1 << 20;
  options.imageLimits.maxDimension = 2048;
  options.imageLimits.maxPixels = 1 << 20;
  return options;
}

bool startsWith(const uint8_t* data, size_t size, const char* prefix, size_t length) {
  return size >= length && std::memcmp(data, prefix, length) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const restir::scene::LoadOptions options = fuzzOptions();
  try {
    if (restir::sniffImageFormat(data, size) != restir::ImageFormat::Unknown) {
      restir::DecodedImage8 image;
      std::string error;
      restir::decodeImageRgba8(data, size, options.imageLimits, image, error);
    } else if (startsWith(data, size, "\x76\x2f\x31\x01", 4)) {
      restir::decodeExr(data, size, "fuzz.exr", 2048);
    } else if (startsWith(data, size, "{\"keyframes\"", 12)) {
      restir::scene::CameraPath::fromJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    } else {
      const bool glb = startsWith(data, size, "glTF", 4);
      restir::scene::loadGltfFromMemory(data, size, glb ? "fuzz.glb" : "fuzz.gltf", RESTIR_FUZZ_SANDBOX_DIR, options);
    }
  } catch (const restir::Error&) {
  }
  return 0;
}
