// PNG/JPEG decoding with signature, size and allocation limits (see image_decode.h): PNG through
// stb_image (built for PNG only, in third_party_impl.cpp), JPEG through libjpeg-turbo (Debian's
// libjpeg62-turbo, fuzzed upstream: stb_image 2.27's JPEG decoder overflowed its Huffman tables
// and shifted by negative amounts on inputs fuzz/fuzz_scene.cpp found).
#include "core/image_decode.h"

#include <algorithm>
#include <climits>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <fmt/format.h>
#include <jpeglib.h>
#include <stb_image.h>

#include "core/stb_budget.h"

namespace restir {
namespace {

const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};

const char* formatName(ImageFormat format) { return format == ImageFormat::Png ? "PNG" : "JPEG"; }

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

// Checks a header's dimensions against the limits.
bool checkDimensions(int w, int h, size_t size, ImageFormat format, const ImageLimits& limits, std::string& error) {
  if (w <= 0 || h <= 0) {
    error = fmt::format("{} of {} x {} pixels", formatName(format), w, h);
    return false;
  }
  const uint64_t width = uint64_t(w), height = uint64_t(h), pixels = width * height;
  if (width > limits.maxDimension || height > limits.maxDimension) {
    error = fmt::format("{} x {} pixels exceed the {} limit per side", width, height, limits.maxDimension);
    return false;
  }
  if (pixels > limits.maxPixels) {
    error = fmt::format("{} x {} pixels exceed the limit of {} pixels", width, height, limits.maxPixels);
    return false;
  }
  if (pixels / limits.maxPixelsPerByte > size) {
    error = fmt::format("{} x {} pixels cannot come from {} bytes of {} (truncated, or a decompression bomb)", width,
                        height, size, formatName(format));
    return false;
  }
  return true;
}

// A PNG's chunks, then its header's dimensions; stb reads only the header here.
bool checkPngHeader(const unsigned char* bytes, size_t size, const ImageLimits& limits, uint32_t& width,
                    uint32_t& height, std::string& error) {
  if (size > size_t(INT_MAX)) {
    error = fmt::format("{} bytes is more than the decoder takes", size);
    return false;
  }
  error = pngChunkError(bytes, size);
  if (!error.empty()) return false;
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, int(size), &w, &h, &channels)) {
    const char* reason = stbi_failure_reason();
    error = fmt::format("corrupt PNG ({})", reason ? reason : "unreadable header");
    return false;
  }
  if (!checkDimensions(w, h, size, ImageFormat::Png, limits, error)) return false;
  width = uint32_t(w);
  height = uint32_t(h);
  return true;
}

// ---- JPEG through libjpeg-turbo ----------------------------------------------------------------

// More scans than any encoder writes (a progressive JPEG has about ten); each costs a pass over
// the coefficients, so thousands of tiny scans are a CPU bomb.
constexpr int kMaxJpegScans = 256;

// libjpeg reports errors through error_exit, which must not return: it longjmps back to
// runJpeg with the message. `manager` first, since libjpeg hands back a jpeg_error_mgr*.
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void jpegErrorExit(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  info->err->format_message(info, errors->message);
  std::longjmp(errors->jump, 1);
}

// Warnings (corrupt entropy data, filled in with grey) are not errors: the image still decodes.
void jpegIgnoreMessage(j_common_ptr, int) {}

void jpegProgress(j_common_ptr info) {
  if (!info->is_decompressor) return;
  if (reinterpret_cast<j_decompress_ptr>(info)->input_scan_number > kMaxJpegScans) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    std::snprintf(errors->message, sizeof(errors->message), "more than %d scans", kMaxJpegScans);
    std::longjmp(errors->jump, 1);
  }
}

// What runJpeg works on and produces; it lives in the caller's frame, so that nothing runJpeg
// changes between setjmp and longjmp is one of its own locals.
struct JpegJob {
  const unsigned char* bytes;
  size_t size;
  const ImageLimits* limits;
  uint32_t width = 0, height = 0;
  unsigned char* pixels = nullptr;  // malloc'ed RGBA8, the caller frees it
  std::string* error;
};

// C-style on purpose: no object with a destructor lives between its setjmp and a longjmp.
bool runJpeg(JpegJob* job) {
  jpeg_decompress_struct info;
  JpegErrors errors;
  jpeg_progress_mgr progress;
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpegErrorExit;
  errors.manager.emit_message = jpegIgnoreMessage;
  errors.message[0] = 0;
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&info);
    *job->error = fmt::format("corrupt JPEG ({})", errors.message);
    return false;
  }
  jpeg_create_decompress(&info);
  progress.progress_monitor = jpegProgress;
  info.progress = &progress;
  jpeg_mem_src(&info, job->bytes, static_cast<unsigned long>(job->size));
  jpeg_read_header(&info, TRUE);
  if (!checkDimensions(int(info.image_width), int(info.image_height), job->size, ImageFormat::Jpeg, *job->limits,
                       *job->error)) {
    jpeg_destroy_decompress(&info);
    return false;
  }
  // libjpeg's large arrays (progressive coefficients) within the same budget as stb's.
  info.mem->max_memory_to_use = long(std::min<uint64_t>(uint64_t(info.image_width) * info.image_height * 32 + (1u << 20),
                                                        uint64_t(LONG_MAX)));
  info.out_color_space = JCS_EXT_RGBA;  // grey and YCbCr alike; CMYK is refused by libjpeg
  jpeg_start_decompress(&info);
  job->width = info.output_width;
  job->height = info.output_height;
  const size_t rowBytes = size_t(job->width) * 4;
  job->pixels = static_cast<unsigned char*>(std::malloc(rowBytes * job->height));
  if (!job->pixels) {
    jpeg_destroy_decompress(&info);
    *job->error = "out of memory decoding a JPEG";
    return false;
  }
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = job->pixels + size_t(info.output_scanline) * rowBytes;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return true;
}

bool decodeJpeg(const unsigned char* bytes, size_t size, const ImageLimits& limits, DecodedImage8& image,
                std::string& error) {
  JpegJob job{bytes, size, &limits, 0, 0, nullptr, &error};
  const bool ok = runJpeg(&job);
  const std::unique_ptr<unsigned char, decltype(&std::free)> owned(job.pixels, &std::free);
  if (!ok) return false;
  image.width = job.width;
  image.height = job.height;
  image.rgba.assign(job.pixels, job.pixels + size_t(job.width) * job.height * 4);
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
  if (format == ImageFormat::Jpeg) return decodeJpeg(bytes, size, limits, image, error);
  uint32_t width = 0, height = 0;
  if (!checkPngHeader(bytes, size, limits, width, height, error)) return false;
  const StbAllocationBudget budget(decodeBudget(width, height, size));
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (!pixels) {
    error = stbError(format);
    return false;
  }
  const std::unique_ptr<stbi_uc, decltype(&stbi_image_free)> owned(pixels, &stbi_image_free);
  if (uint32_t(w) != width || uint32_t(h) != height) {
    error = "corrupt PNG (size changed while decoding)";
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
  if (!checkPngHeader(bytes, size, limits, width, height, error)) return false;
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
