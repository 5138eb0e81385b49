// glTF 2.0 loader (.gltf and .glb) on top of tinygltf: validates the whole file first (every
// index and byte range), then converts nodes, meshes, materials, textures, lights and cameras
// into a Scene. Called by loadScene (loader.cpp) and loadGltfFromMemory (the fuzz target).
//
// Hostile files: before tinygltf sees the JSON its nesting depth is bounded (tinygltf recurses
// per level) and its index-valued integers are checked to fit an int (tinygltf truncates them);
// the GLB chunk layout is checked against the file; external files are read through a sandbox
// (regular files only, with a size limit, inside the scene's folder unless
// LoadOptions::allowOutsideUris); byte ranges are checked in 64 bits with explicit overflow
// checks; element counts must be backed by bytes; the geometry the file expands into is
// bounded by a multiple of its size; images are PNG or JPEG by signature, with pixel limits.
#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include <fmt/format.h>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "core/error.h"
#include "core/image_decode.h"
#include "core/json_limits.h"
#include "core/safe_file.h"
#include "scene/geometry.h"
#include "scene/loader.h"

namespace restir::scene {

namespace {

namespace fs = std::filesystem;

// Extensions the loader implements. Only these may appear in extensionsRequired.
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_mesh_quantization"};

// Larger element counts than this are refused (a corrupt count, not a real scene).
constexpr size_t kMaxAccessorCount = size_t(1) << 31;

// The CPU geometry a file may expand into (vertices, indices, emissive triangles): this much
// plus kExpansionFactor times its bytes (the scene file and its external buffers). Un-indexing
// one-byte indices into 48-byte vertices expands ~50-fold, a triangle fan ~150-fold; only a
// file that reuses its data over and over (thousands of primitives on one accessor, one
// emissive mesh instanced a million times) goes beyond.
constexpr uint64_t kExpansionSlack = uint64_t(64) << 20;
constexpr uint64_t kExpansionFactor = 256;

// Keys whose integer values tinygltf stores in an int (truncating larger ones silently, so
// `"mesh": 4294967296` would become mesh 0). Also sparse "count" and "byteOffset", and the
// values of "attributes" / "targets" objects.
const std::set<std::string, std::less<>> kIntKeys = {
    "buffer",  "bufferView", "componentType", "indices", "material", "mode",      "mesh",
    "camera",  "skin",       "children",      "nodes",   "scene",    "index",     "texCoord",
    "source",  "sampler",    "target",        "magFilter", "minFilter", "wrapS", "wrapT",
    "light",   "joints",     "skeleton",      "inverseBindMatrices", "input", "output", "node",
    "width",   "height",     "byteStride"};

std::string firstLine(const std::string& text) {
  std::istringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) return line;
  }
  return "unknown error";
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

// External files (buffer and image URIs) as tinygltf and the image decoder see them: regular
// files only, at most LoadOptions::maxFileBytes each, inside `root` (the scene's folder) unless
// outside files are allowed. tinygltf's default callbacks would open FIFOs and devices, expand
// `~` and `$VAR` with wordexp, and try the current directory as well.
class FileSandbox {
 public:
  FileSandbox(const fs::path& root, const LoadOptions& options) : m_options(options) {
    std::error_code ec;
    m_root = fs::weakly_canonical(fs::absolute(root, ec), ec);
    if (ec) m_root = fs::absolute(root).lexically_normal();
    m_rootPrefix = m_root.string();
    if (m_rootPrefix.empty() || m_rootPrefix.back() != '/') m_rootPrefix += '/';
  }

  const fs::path& root() const { return m_root; }
  uint64_t bytesRead() const { return m_bytesRead; }
  const std::string& lastError() const { return m_lastError; }

  // Reads `uri` (percent-decoded already), relative to the root; false with `error` set.
  bool read(const std::string& uri, uint64_t maxBytes, std::vector<unsigned char>& bytes, std::string& error) {
    fs::path resolved;
    if (!resolve(fs::path(uri), resolved, error)) return false;
    if (!readRegularFile(resolved.string(), maxBytes, bytes, error)) return false;
    m_bytesRead += bytes.size();
    return true;
  }

  void install(tinygltf::TinyGLTF& gltf) {
    tinygltf::FsCallbacks callbacks{};
    callbacks.FileExists = &FileSandbox::fileExists;
    callbacks.ExpandFilePath = [](const std::string& path, void*) { return path; };
    callbacks.ReadWholeFile = &FileSandbox::readWholeFile;
    callbacks.WriteWholeFile = [](std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
      if (err) *err = "writing is disabled";
      return false;
    };
    callbacks.user_data = this;
    gltf.SetFsCallbacks(callbacks);
  }

 private:
  // `path` relative to the root (or absolute), made canonical (symbolic links resolved).
  bool resolve(const fs::path& path, fs::path& resolved, std::string& error) const {
    if (path.empty()) {
      error = "empty URI";
      return false;
    }
    if (path.is_absolute() && !m_options.allowOutsideUris) {
      error = "is an absolute path (allowed with --allow-outside-uris)";
      return false;
    }
    std::error_code ec;
    resolved = fs::weakly_canonical(path.is_absolute() ? path : m_root / path, ec);
    if (ec) resolved = (path.is_absolute() ? path : m_root / path).lexically_normal();
    if (m_options.allowOutsideUris) return true;
    const auto [rootEnd, pathEnd] = std::mismatch(m_root.begin(), m_root.end(), resolved.begin(), resolved.end());
    (void)pathEnd;
    if (rootEnd != m_root.end()) {
      error = "resolves outside the scene's folder (allowed with --allow-outside-uris)";
      return false;
    }
    return true;
  }

  // tinygltf joins the URI to the base folder we give it (the root, absolute) and then to "."
  // (the current directory), which is never searched. Paths outside the root "exist" so that
  // readWholeFile can say why they are refused.
  static bool fileExists(const std::string& path, void* user) {
    auto* self = static_cast<FileSandbox*>(user);
    if (path.rfind(self->m_rootPrefix, 0) != 0) return false;
    fs::path resolved;
    std::string error;
    if (!self->resolve(fs::path(path.substr(self->m_rootPrefix.size())), resolved, error)) return true;
    std::error_code ec;
    return fs::exists(resolved, ec);
  }

  static bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto* self = static_cast<FileSandbox*>(user);
    const std::string uri = path.rfind(self->m_rootPrefix, 0) == 0 ? path.substr(self->m_rootPrefix.size()) : path;
    std::string error;
    if (!self->read(uri, self->m_options.maxFileBytes, *out, error)) {
      self->m_lastError = fmt::format("external file '{}' {}", uri, error);
      if (err) *err = error;
      return false;
    }
    return true;
  }

  const LoadOptions& m_options;
  fs::path m_root;
  std::string m_rootPrefix;  // m_root with a trailing '/'
  uint64_t m_bytesRead = 0;
  std::string m_lastError;
};

// a + b and a * b in 64 bits; false on overflow.
bool addChecked(uint64_t a, uint64_t b, uint64_t& sum) { return !__builtin_add_overflow(a, b, &sum); }
bool mulChecked(uint64_t a, uint64_t b, uint64_t& product) { return !__builtin_mul_overflow(a, b, &product); }

// A double that is finite as a float too (1e300 is a finite double, but no float).
bool finiteFloat(double v) { return std::isfinite(v) && std::abs(v) <= double(std::numeric_limits<float>::max()); }

// %XX decoding of relative URIs ("my%20image.png").
std::string percentDecode(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

size_t componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // INT and DOUBLE are not valid glTF 2.0 accessor types
  }
}

size_t componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

std::string typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return fmt::format("type {}", type);
  }
}

// One component at `bytes` as a float; normalized integers map to [0,1] or [-1,1].
float readComponent(const unsigned char* bytes, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float value;
      std::memcpy(&value, bytes, 4);
      return value;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? bytes[0] / 255.0f : static_cast<float>(bytes[0]);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float value = static_cast<float>(static_cast<int8_t>(bytes[0]));
      return normalized ? std::max(value / 127.0f, -1.0f) : value;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t value;
      std::memcpy(&value, bytes, 2);
      return normalized ? value / 65535.0f : static_cast<float>(value);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t value;
      std::memcpy(&value, bytes, 2);
      return normalized ? std::max(value / 32767.0f, -1.0f) : static_cast<float>(value);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t value;
      std::memcpy(&value, bytes, 4);
      return normalized ? static_cast<float>(value / 4294967295.0) : static_cast<float>(value);
    }
    default: return 0.0f;
  }
}

uint32_t readUnsigned(const unsigned char* bytes, int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return bytes[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t value;
      std::memcpy(&value, bytes, 2);
      return value;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t value;
      std::memcpy(&value, bytes, 4);
      return value;
    }
    default: return 0;
  }
}

bool allFinite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), finiteFloat);
}

glm::vec3 anyPerpendicular(const glm::vec3& n) {
  const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(axis, n));
}

// Image-loader callback: tinygltf calls it with the decoded bytes of each data-URI image (and
// with bufferView images, which are read after their byte range is validated). Nothing is
// decoded here: images are decoded when a material uses them (decodedImage).
struct ImageLoaderState {
  std::map<int, std::vector<unsigned char>> dataUriBytes;  // glTF image -> encoded PNG/JPEG bytes
};

bool loadImageCallback(tinygltf::Image* image, const int imageIndex, std::string* err, std::string* warn,
                       int requiredWidth, int requiredHeight, const unsigned char* bytes, int size,
                       void* userData) {
  (void)err;
  (void)warn;
  (void)requiredWidth;
  (void)requiredHeight;
  if (image->bufferView >= 0 || size <= 0) return true;
  auto* state = static_cast<ImageLoaderState*>(userData);
  state->dataUriBytes[imageIndex].assign(bytes, bytes + size);
  return true;
}

class GltfLoader {
 public:
  // `source`: the path Scene::source records; `fileName`: the prefix of every message; external
  // files are looked up in `baseDir`.
  GltfLoader(std::vector<unsigned char> bytes, const std::string& source, const std::string& fileName,
             const fs::path& baseDir, bool binaryByName, const LoadOptions& options)
      : m_source(source),
        m_fileName(fileName),
        m_bytes(std::move(bytes)),
        m_binaryByName(binaryByName),
        m_options(options),
        m_sandbox(baseDir, options) {}

  Scene load() {
    parse();
    checkExtensions();
    validate();
    m_scene.source = m_source;
    convertMaterials();
    convertMeshes();
    traverseNodes();
    finishMaterials();
    if (m_scene.triangleCount() == 0) {
      fail(m_skippedPrimitives > 0
               ? fmt::format("no triangles to render ({} primitive(s) skipped: points, lines or empty)",
                             m_skippedPrimitives)
               : std::string("no triangles to render in the default scene"));
    }
    checkSceneExtent();
    return std::move(m_scene);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw Error(m_fileName + ": " + problem); }
  void warn(const std::string& message) { m_scene.warnings.push_back(m_fileName + ": " + message); }

  // ---- Parsing -------------------------------------------------------------------------------
  void parse() {
    const bool binary = m_bytes.size() >= 4 && std::memcmp(m_bytes.data(), "glTF", 4) == 0;
    std::string_view json;
    uint32_t glbLength = 0;
    if (m_binaryByName || binary) {
      checkGlb(glbLength);
      uint32_t jsonLength;
      std::memcpy(&jsonLength, m_bytes.data() + 12, 4);
      json = std::string_view(reinterpret_cast<const char*>(m_bytes.data()) + 20, jsonLength);
    } else {
      if (m_bytes.empty()) fail("empty file");
      if (m_bytes.size() > std::numeric_limits<unsigned int>::max()) fail("file larger than 4 GiB");
      json = std::string_view(reinterpret_cast<const char*>(m_bytes.data()), m_bytes.size());
    }
    // Depth first: tinygltf turns the document into tinygltf::Value recursively.
    if (const std::string deep = jsonDepthError(json); !deep.empty()) fail(deep);
    nlohmann::json document;
    try {
      document = nlohmann::json::parse(json.begin(), json.end());
    } catch (const nlohmann::json::exception& e) {
      std::string what = firstLine(e.what());
      if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos)
        what = what.substr(what.find("] ") + 2);
      fail("malformed JSON: " + what);
    }
    checkJsonIntegers(document);
    checkImageBufferViews(document);

    tinygltf::TinyGLTF gltf;
    ImageLoaderState imageState;
    gltf.SetImageLoader(&loadImageCallback, &imageState);
    m_sandbox.install(gltf);
    std::string err, warning;
    const std::string baseDir = m_sandbox.root().string();
    bool ok = false;
    if (binary) {
      ok = gltf.LoadBinaryFromMemory(&m_model, &err, &warning, m_bytes.data(), glbLength, baseDir);
    } else {
      ok = gltf.LoadASCIIFromString(&m_model, &err, &warning, json.data(), static_cast<unsigned int>(json.size()),
                                    baseDir);
    }
    if (!ok) {
      std::string message = !m_sandbox.lastError().empty() ? m_sandbox.lastError() : firstLine(err.empty() ? warning : err);
      // tinygltf quotes whole data URIs: keep the message to one readable line.
      if (message.size() > 200) message = message.substr(0, 200) + "...";
      fail(message);
    }
    if (!warning.empty()) {
      std::istringstream lines(warning);
      std::string line;
      while (std::getline(lines, line)) {
        if (!line.empty()) warn(line);
      }
    }
    m_dataUriImages = std::move(imageState.dataUriBytes);
    m_inputBytes = m_bytes.size() + m_sandbox.bytesRead();
    m_bytes.clear();
    m_bytes.shrink_to_fit();
  }

  // GLB layout: 12-byte header (magic, version, length), then chunks of (length, type, data):
  // JSON first, then optionally BIN. Every chunk must lie inside the length the header gives,
  // and that inside the file (tinygltf forgets the BIN chunk's own 8-byte header).
  void checkGlb(uint32_t& length) const {
    const std::vector<unsigned char>& bytes = m_bytes;
    auto u32 = [&](size_t offset) {
      uint32_t value;
      std::memcpy(&value, bytes.data() + offset, 4);
      return value;
    };
    if (bytes.size() < 12) fail(fmt::format("truncated GLB: {} bytes, the header alone is 12", bytes.size()));
    if (std::memcmp(bytes.data(), "glTF", 4) != 0) fail("bad GLB magic (expected 'glTF')");
    if (u32(4) != 2) fail(fmt::format("unsupported GLB version {} (expected 2)", u32(4)));
    length = u32(8);
    if (length > bytes.size())
      fail(fmt::format("truncated GLB: header says {} bytes, the file has {}", length, bytes.size()));
    if (length < 20) fail("truncated GLB: no JSON chunk");
    if (u32(16) != 0x4E4F534Au) fail("GLB first chunk is not JSON");
    const uint64_t jsonEnd = 20ull + u32(12);
    if (jsonEnd > length)
      fail(fmt::format("truncated GLB: JSON chunk of {} bytes does not fit in the file", u32(12)));
    if (u32(12) == 0) fail("GLB JSON chunk is empty");
    if (jsonEnd < length) {
      if (jsonEnd + 8 > length) fail("truncated GLB: the chunk after JSON has no complete header");
      const uint64_t binEnd = jsonEnd + 8 + u32(size_t(jsonEnd));
      if (binEnd > length)
        fail(fmt::format("truncated GLB: BIN chunk of {} bytes does not fit in the file ({} bytes after its header)",
                         u32(size_t(jsonEnd)), length - jsonEnd - 8));
    }
  }

  // Integers that tinygltf keeps as int must fit one. User data under "extras" is left alone.
  void checkJsonIntegers(const nlohmann::json& root) const {
    struct Item {
      const nlohmann::json* value;
      std::string_view key;  // the object key it is under (array elements inherit it)
      bool sparse;           // inside an accessor's "sparse" object
      bool indexValues;      // a value of "attributes" or of a morph target
    };
    std::vector<Item> stack{{&root, "", false, false}};
    while (!stack.empty()) {
      const Item item = stack.back();
      stack.pop_back();
      const nlohmann::json& value = *item.value;
      if (value.is_object()) {
        const bool attributes = item.key == "attributes" || item.key == "targets";
        for (auto it = value.begin(); it != value.end(); ++it) {
          if (it.key() == "extras") continue;
          stack.push_back({&it.value(), it.key(), item.sparse || item.key == "sparse", attributes});
        }
      } else if (value.is_array()) {
        for (const nlohmann::json& element : value) stack.push_back({&element, item.key, item.sparse, item.indexValues});
      } else if (value.is_number_integer()) {
        const bool isInt = item.indexValues || kIntKeys.count(item.key) > 0 ||
                           (item.sparse && (item.key == "count" || item.key == "byteOffset"));
        if (!isInt) continue;
        const bool fits = value.is_number_unsigned() ? value.get<uint64_t>() <= uint64_t(INT_MAX)
                                                     : value.get<int64_t>() >= INT_MIN && value.get<int64_t>() <= INT_MAX;
        if (!fits) fail(fmt::format("\"{}\": {} is out of range (at most {})", item.key, value.dump(), INT_MAX));
      }
    }
  }

  // tinygltf hands an image's bufferView bytes to the image callback while it parses, before
  // any validation: the view must lie inside its buffer's declared byteLength (the size
  // tinygltf then insists the buffer's data has).
  void checkImageBufferViews(const nlohmann::json& root) const {
    if (!root.is_object() || !root.contains("images") || !root["images"].is_array()) return;
    const nlohmann::json& views = root.contains("bufferViews") ? root["bufferViews"] : nlohmann::json();
    const nlohmann::json& buffers = root.contains("buffers") ? root["buffers"] : nlohmann::json();
    auto unsignedAt = [](const nlohmann::json& object, const char* key, uint64_t& out) {
      if (!object.is_object() || !object.contains(key)) return false;
      const nlohmann::json& v = object[key];
      if (!v.is_number_unsigned()) return false;
      out = v.get<uint64_t>();
      return true;
    };
    for (const nlohmann::json& image : root["images"]) {
      uint64_t viewIndex = 0, bufferIndex = 0, bufferLength = 0, offset = 0, length = 0, end = 0;
      if (!unsignedAt(image, "bufferView", viewIndex)) continue;
      if (!views.is_array() || viewIndex >= views.size()) continue;  // tinygltf reports it
      const nlohmann::json& view = views[size_t(viewIndex)];
      if (!unsignedAt(view, "buffer", bufferIndex) || !buffers.is_array() || bufferIndex >= buffers.size()) continue;
      if (!unsignedAt(buffers[size_t(bufferIndex)], "byteLength", bufferLength)) continue;
      unsignedAt(view, "byteOffset", offset);
      unsignedAt(view, "byteLength", length);
      if (!addChecked(offset, length, end) || end > bufferLength)
        fail(fmt::format("bufferView {} (bytes {}..{}) is out of range of buffer {} ({} bytes)", viewIndex, offset,
                         end, bufferIndex, bufferLength));
    }
  }

  void checkExtensions() {
    for (const std::string& name : m_model.extensionsRequired) {
      if (!kSupportedExtensions.count(name)) fail("unsupported required extension " + name);
    }
    for (const std::string& name : m_model.extensionsUsed) {
      if (!kSupportedExtensions.count(name)) warn("extension " + name + " is not supported; ignored");
    }
    m_quantized = std::count(m_model.extensionsUsed.begin(), m_model.extensionsUsed.end(),
                             "KHR_mesh_quantization") > 0;
    if (!m_model.skins.empty()) warn("skins are not supported; meshes are rendered in their bind pose");
    if (!m_model.animations.empty()) warn("animations are not supported; the first frame is rendered");
  }

  // ---- Validation: every index and byte range, before any data is read ----------------------
  void validate() {
    const tinygltf::Model& model = m_model;
    for (size_t i = 0; i < model.bufferViews.size(); ++i) {
      const tinygltf::BufferView& view = model.bufferViews[i];
      if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
        fail(fmt::format("bufferView {} references buffer {}, but the file has {} buffer(s)", i, view.buffer,
                         model.buffers.size()));
      const size_t bufferSize = model.buffers[size_t(view.buffer)].data.size();
      if (view.byteOffset > bufferSize || view.byteLength > bufferSize - view.byteOffset)
        fail(fmt::format("bufferView {} (bytes {}..{}) is out of range of buffer {} ({} bytes)", i,
                         view.byteOffset, view.byteOffset + view.byteLength, view.buffer, bufferSize));
      if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252))
        fail(fmt::format("bufferView {} has byteStride {} (must be 4..252)", i, view.byteStride));
    }
    for (size_t i = 0; i < model.accessors.size(); ++i) validateAccessor(i);
    for (size_t i = 0; i < model.images.size(); ++i) {
      const int view = model.images[i].bufferView;
      if (view >= 0 && size_t(view) >= model.bufferViews.size())
        fail(fmt::format("image {} references bufferView {}, but the file has {}", i, view,
                         model.bufferViews.size()));
    }
    // Textures: a bad reference is an error when a material uses the texture, and only a
    // warning otherwise (the shared CornellBox has an unused texture with no image).
    std::set<size_t> usedTextures;
    for (const tinygltf::Material& material : model.materials) {
      for (int index : {material.pbrMetallicRoughness.baseColorTexture.index,
                        material.pbrMetallicRoughness.metallicRoughnessTexture.index, material.normalTexture.index,
                        material.occlusionTexture.index, material.emissiveTexture.index}) {
        if (index >= 0) usedTextures.insert(size_t(index));
      }
    }
    for (size_t i = 0; i < model.textures.size(); ++i) {
      const tinygltf::Texture& texture = model.textures[i];
      std::string problem;
      if (texture.source >= 0 && size_t(texture.source) >= model.images.size())
        problem = fmt::format("texture {} references image {}, but the file has {} image(s)", i, texture.source,
                              model.images.size());
      else if (texture.sampler >= 0 && size_t(texture.sampler) >= model.samplers.size())
        problem = fmt::format("texture {} references sampler {}, but the file has {} sampler(s)", i,
                              texture.sampler, model.samplers.size());
      if (problem.empty()) continue;
      if (usedTextures.count(i)) fail(problem);
      warn(problem + " (the texture is not used)");
    }
    for (size_t i = 0; i < model.materials.size(); ++i) {
      const tinygltf::Material& material = model.materials[i];
      const std::pair<const char*, int> slots[] = {
          {"baseColorTexture", material.pbrMetallicRoughness.baseColorTexture.index},
          {"metallicRoughnessTexture", material.pbrMetallicRoughness.metallicRoughnessTexture.index},
          {"normalTexture", material.normalTexture.index},
          {"occlusionTexture", material.occlusionTexture.index},
          {"emissiveTexture", material.emissiveTexture.index}};
      for (const auto& [slot, index] : slots) {
        if (index >= 0 && size_t(index) >= model.textures.size())
          fail(fmt::format("material {} {} references texture {}, but the file has {} texture(s)", i, slot, index,
                           model.textures.size()));
      }
      if (material.pbrMetallicRoughness.baseColorFactor.size() != 4 ||
          !allFinite(material.pbrMetallicRoughness.baseColorFactor) ||
          (!material.emissiveFactor.empty() && material.emissiveFactor.size() != 3) ||
          !allFinite(material.emissiveFactor))
        fail(fmt::format("material {} has an invalid baseColorFactor or emissiveFactor", i));
      if (!finiteFloat(material.pbrMetallicRoughness.metallicFactor) ||
          !finiteFloat(material.pbrMetallicRoughness.roughnessFactor) || !finiteFloat(material.normalTexture.scale) ||
          !finiteFloat(material.alphaCutoff))
        fail(fmt::format("material {} has a non-finite metallic, roughness, normal scale or alpha cutoff", i));
    }
    for (size_t m = 0; m < model.meshes.size(); ++m) {
      const tinygltf::Mesh& mesh = model.meshes[m];
      if (mesh.primitives.empty()) fail(fmt::format("mesh {} has no primitives", m));
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const tinygltf::Primitive& primitive = mesh.primitives[p];
        for (const auto& [name, accessor] : primitive.attributes) {
          if (accessor < 0 || size_t(accessor) >= model.accessors.size())
            fail(fmt::format("mesh {} primitive {} attribute {} references accessor {}, but the file has {}", m, p,
                             name, accessor, model.accessors.size()));
        }
        if (primitive.indices >= 0 && size_t(primitive.indices) >= model.accessors.size())
          fail(fmt::format("mesh {} primitive {} indices reference accessor {}, but the file has {}", m, p,
                           primitive.indices, model.accessors.size()));
        if (primitive.material >= 0 && size_t(primitive.material) >= model.materials.size())
          fail(fmt::format("mesh {} primitive {} references material {}, but the file has {} material(s)", m, p,
                           primitive.material, model.materials.size()));
        if (primitive.mode < -1 || primitive.mode > TINYGLTF_MODE_TRIANGLE_FAN)
          fail(fmt::format("mesh {} primitive {} has invalid mode {}", m, p, primitive.mode));
      }
    }
    for (size_t i = 0; i < model.cameras.size(); ++i) validateCamera(i);
    for (size_t i = 0; i < model.lights.size(); ++i) {
      const tinygltf::Light& light = model.lights[i];
      if (!finiteFloat(light.intensity) || light.intensity < 0.0 || !allFinite(light.color) ||
          (!light.color.empty() && light.color.size() != 3) || !finiteFloat(light.range) || light.range < 0.0)
        fail(fmt::format("light {} has a negative or non-finite intensity, colour or range "
                         "(values beyond 3.4e38 overflow a float)", i));
      if (!finiteFloat(light.spot.innerConeAngle) || !finiteFloat(light.spot.outerConeAngle))
        fail(fmt::format("light {} has a non-finite cone angle", i));
      // The radiance the shaders compute, colour times intensity, must stay a float too.
      for (double c : light.color) {
        if (!finiteFloat(c * light.intensity))
          fail(fmt::format("light {}: colour times intensity ({} x {}) overflows a float", i, c, light.intensity));
      }
    }
    validateNodes();
    if (model.defaultScene >= 0 && size_t(model.defaultScene) >= model.scenes.size() && !model.scenes.empty())
      fail(fmt::format("default scene {} does not exist (the file has {})", model.defaultScene,
                       model.scenes.size()));
    for (size_t s = 0; s < model.scenes.size(); ++s) {
      for (int node : model.scenes[s].nodes) {
        if (node < 0 || size_t(node) >= model.nodes.size())
          fail(fmt::format("scene {} references node {}, but the file has {} node(s)", s, node, model.nodes.size()));
      }
    }
  }

  void validateAccessor(size_t i) {
    const tinygltf::Accessor& accessor = m_model.accessors[i];
    const uint64_t size = componentSize(accessor.componentType);
    const uint64_t components = componentCount(accessor.type);
    if (size == 0) fail(fmt::format("accessor {} has unsupported componentType {}", i, accessor.componentType));
    if (components == 0) fail(fmt::format("accessor {} has an invalid type", i));
    if (accessor.count > kMaxAccessorCount) fail(fmt::format("accessor {} count {} is too large", i, accessor.count));
    const uint64_t elementSize = size * components;
    if (accessor.bufferView >= 0) {
      if (size_t(accessor.bufferView) >= m_model.bufferViews.size())
        fail(fmt::format("accessor {} references bufferView {}, but the file has {} bufferView(s)", i,
                         accessor.bufferView, m_model.bufferViews.size()));
      const tinygltf::BufferView& view = m_model.bufferViews[size_t(accessor.bufferView)];
      const uint64_t stride = view.byteStride ? view.byteStride : elementSize;
      if (stride < elementSize)
        fail(fmt::format("accessor {}: byteStride {} of bufferView {} is smaller than an element ({} bytes)", i,
                         stride, accessor.bufferView, elementSize));
      if (accessor.count > 0) {
        // byteOffset + stride * (count - 1) + elementSize, each step checked: a byteOffset near
        // 2^64 must not wrap around to a small end.
        uint64_t end = 0;
        const bool fits = mulChecked(uint64_t(accessor.count - 1), stride, end) && addChecked(end, elementSize, end) &&
                          addChecked(end, uint64_t(accessor.byteOffset), end);
        if (!fits || end > view.byteLength)
          fail(fmt::format("accessor {} reads past the end of bufferView {} (needs {} bytes, has {})", i,
                           accessor.bufferView, fits ? fmt::format("{}", end) : std::string("more than 2^64"),
                           view.byteLength));
      }
    } else if (accessor.count > m_inputBytes) {
      // Without a bufferView the elements are zeros (plus sparse values): nothing in the file
      // backs the count, so it may not exceed the file's size.
      fail(fmt::format("accessor {} has {} elements but no bufferView; more than the file's {} bytes", i,
                       accessor.count, m_inputBytes));
    }
    if (accessor.sparse.isSparse) {
      const auto& sparse = accessor.sparse;
      if (sparse.count < 1 || size_t(sparse.count) > accessor.count)
        fail(fmt::format("accessor {} sparse count {} is out of range (1..{})", i, sparse.count, accessor.count));
      const int views[2] = {sparse.indices.bufferView, sparse.values.bufferView};
      for (int view : views) {
        if (view < 0 || size_t(view) >= m_model.bufferViews.size())
          fail(fmt::format("accessor {} sparse data references bufferView {}, but the file has {}", i, view,
                           m_model.bufferViews.size()));
      }
      const uint64_t indexSize = componentSize(sparse.indices.componentType);
      if (indexSize == 0 || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
          sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
          sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail(fmt::format("accessor {} sparse indices have an invalid componentType", i));
      // sparse.count < 2^31 and the offsets are ints: no overflow in 64 bits.
      const uint64_t indicesEnd = uint64_t(std::max(sparse.indices.byteOffset, 0)) + uint64_t(sparse.count) * indexSize;
      const uint64_t valuesEnd = uint64_t(std::max(sparse.values.byteOffset, 0)) + uint64_t(sparse.count) * elementSize;
      if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0 ||
          indicesEnd > m_model.bufferViews[size_t(views[0])].byteLength ||
          valuesEnd > m_model.bufferViews[size_t(views[1])].byteLength)
        fail(fmt::format("accessor {} sparse data reads past the end of its bufferView", i));
    }
  }

  void validateCamera(size_t i) {
    const tinygltf::Camera& camera = m_model.cameras[i];
    if (camera.type == "perspective") {
      const tinygltf::PerspectiveCamera& p = camera.perspective;
      if (!finiteFloat(p.yfov) || p.yfov <= 0.0 || p.yfov >= 3.14159265)
        fail(fmt::format("camera {} has an invalid yfov {} (must be in (0, pi))", i, p.yfov));
      // tinygltf stores an absent aspectRatio as 0, so only a negative one is detectably bad.
      if (!finiteFloat(p.aspectRatio) || p.aspectRatio < 0.0)
        fail(fmt::format("camera {} has an invalid aspectRatio {} (must be > 0)", i, p.aspectRatio));
      if (!finiteFloat(p.znear) || p.znear <= 0.0)
        fail(fmt::format("camera {} has an invalid znear {} (must be > 0)", i, p.znear));
      if (!finiteFloat(p.zfar) || p.zfar < 0.0 || (p.zfar > 0.0 && p.zfar <= p.znear))
        fail(fmt::format("camera {} has an invalid zfar {} (must be > znear)", i, p.zfar));
    } else if (camera.type == "orthographic") {
      const tinygltf::OrthographicCamera& o = camera.orthographic;
      if (!finiteFloat(o.xmag) || !finiteFloat(o.ymag) || float(o.xmag) == 0.0f || float(o.ymag) == 0.0f)
        fail(fmt::format("camera {} has an invalid xmag/ymag (must be non-zero)", i));
      if (!finiteFloat(o.znear) || o.znear < 0.0 || !finiteFloat(o.zfar) || float(o.zfar) <= float(o.znear))
        fail(fmt::format("camera {} has an invalid znear/zfar (need 0 <= znear < zfar)", i));
    } else {
      fail(fmt::format("camera {} has unknown type '{}'", i, camera.type));
    }
  }

  void validateNodes() {
    const auto& nodes = m_model.nodes;
    std::vector<int> parent(nodes.size(), -1);
    for (size_t i = 0; i < nodes.size(); ++i) {
      const tinygltf::Node& node = nodes[i];
      if (node.mesh >= 0 && size_t(node.mesh) >= m_model.meshes.size())
        fail(fmt::format("node {} references mesh {}, but the file has {} mesh(es)", i, node.mesh,
                         m_model.meshes.size()));
      if (node.camera >= 0 && size_t(node.camera) >= m_model.cameras.size())
        fail(fmt::format("node {} references camera {}, but the file has {} camera(s)", i, node.camera,
                         m_model.cameras.size()));
      const int light = nodeLight(node);
      if (light != -1 && (light < 0 || size_t(light) >= m_model.lights.size()))
        fail(fmt::format("node {} references light {}, but the file has {} light(s)", i, light,
                         m_model.lights.size()));
      if ((!node.matrix.empty() && node.matrix.size() != 16) ||
          (!node.translation.empty() && node.translation.size() != 3) ||
          (!node.rotation.empty() && node.rotation.size() != 4) || (!node.scale.empty() && node.scale.size() != 3))
        fail(fmt::format("node {} has a transform property of the wrong length", i));
      if (!allFinite(node.matrix) || !allFinite(node.translation) || !allFinite(node.rotation) ||
          !allFinite(node.scale))
        fail(fmt::format("node {} has a non-finite (NaN or infinite) transform", i));
      for (int child : node.children) {
        if (child < 0 || size_t(child) >= nodes.size())
          fail(fmt::format("node {} references child node {}, but the file has {} node(s)", i, child, nodes.size()));
        if (size_t(child) == i) fail(fmt::format("node cycle: node {} is its own child", i));
        if (parent[size_t(child)] != -1)
          fail(fmt::format("node {} has two parents (nodes {} and {})", child, parent[size_t(child)], i));
        parent[size_t(child)] = static_cast<int>(i);
      }
    }
    // With one parent per node, a cycle is a parent chain that never reaches a root.
    std::vector<uint8_t> state(nodes.size(), 0);  // 0 unvisited, 1 on the current chain, 2 known acyclic
    for (size_t start = 0; start < nodes.size(); ++start) {
      std::vector<size_t> chain;
      size_t node = start;
      while (true) {
        if (state[node] == 2) break;
        if (state[node] == 1) fail(fmt::format("node cycle through node {}", node));
        state[node] = 1;
        chain.push_back(node);
        if (parent[node] < 0) break;
        node = size_t(parent[node]);
      }
      for (size_t visited : chain) state[visited] = 2;
    }
  }

  static int nodeLight(const tinygltf::Node& node) {
    auto it = node.extensions.find("KHR_lights_punctual");
    if (it == node.extensions.end() || !it->second.IsObject() || !it->second.Has("light")) return -1;
    const tinygltf::Value& light = it->second.Get("light");
    return light.IsNumber() ? light.GetNumberAsInt() : -2;
  }

  // ---- Accessor reading (ranges already validated) -------------------------------------------
  std::vector<float> readFloats(int accessorIndex, size_t components) const {
    const tinygltf::Accessor& accessor = m_model.accessors[size_t(accessorIndex)];
    const size_t elementSize = componentSize(accessor.componentType) * componentCount(accessor.type);
    const size_t size = componentSize(accessor.componentType);
    std::vector<float> out(accessor.count * components, 0.0f);
    if (accessor.bufferView >= 0) {
      const tinygltf::BufferView& view = m_model.bufferViews[size_t(accessor.bufferView)];
      const unsigned char* base =
          m_model.buffers[size_t(view.buffer)].data.data() + view.byteOffset + accessor.byteOffset;
      const size_t stride = view.byteStride ? view.byteStride : elementSize;
      for (size_t i = 0; i < accessor.count; ++i) {
        for (size_t c = 0; c < components; ++c)
          out[i * components + c] = readComponent(base + i * stride + c * size, accessor.componentType, accessor.normalized);
      }
    }
    if (accessor.sparse.isSparse) {
      const auto& sparse = accessor.sparse;
      const tinygltf::BufferView& indexView = m_model.bufferViews[size_t(sparse.indices.bufferView)];
      const tinygltf::BufferView& valueView = m_model.bufferViews[size_t(sparse.values.bufferView)];
      const unsigned char* indices =
          m_model.buffers[size_t(indexView.buffer)].data.data() + indexView.byteOffset + sparse.indices.byteOffset;
      const unsigned char* values =
          m_model.buffers[size_t(valueView.buffer)].data.data() + valueView.byteOffset + sparse.values.byteOffset;
      const size_t indexSize = componentSize(sparse.indices.componentType);
      for (size_t s = 0; s < size_t(sparse.count); ++s) {
        const uint32_t target = readUnsigned(indices + s * indexSize, sparse.indices.componentType);
        if (target >= accessor.count)
          fail(fmt::format("accessor {} sparse index {} >= count {}", accessorIndex, target, accessor.count));
        for (size_t c = 0; c < components; ++c)
          out[target * components + c] =
              readComponent(values + s * elementSize + c * size, accessor.componentType, accessor.normalized);
      }
    }
    return out;
  }

  // Index accessors stay integers throughout, sparse substitutions included (through float,
  // 0xFFFFFFFF would be an undefined conversion and values above 2^24 would lose bits).
  std::vector<uint32_t> readIndices(int accessorIndex) const {
    const tinygltf::Accessor& accessor = m_model.accessors[size_t(accessorIndex)];
    std::vector<uint32_t> out(accessor.count, 0u);
    const size_t size = componentSize(accessor.componentType);
    if (accessor.bufferView >= 0) {
      const tinygltf::BufferView& view = m_model.bufferViews[size_t(accessor.bufferView)];
      const unsigned char* base =
          m_model.buffers[size_t(view.buffer)].data.data() + view.byteOffset + accessor.byteOffset;
      const size_t stride = view.byteStride ? view.byteStride : size;
      for (size_t i = 0; i < accessor.count; ++i) out[i] = readUnsigned(base + i * stride, accessor.componentType);
    }
    if (accessor.sparse.isSparse) {
      const auto& sparse = accessor.sparse;
      const tinygltf::BufferView& indexView = m_model.bufferViews[size_t(sparse.indices.bufferView)];
      const tinygltf::BufferView& valueView = m_model.bufferViews[size_t(sparse.values.bufferView)];
      const unsigned char* indices =
          m_model.buffers[size_t(indexView.buffer)].data.data() + indexView.byteOffset + sparse.indices.byteOffset;
      const unsigned char* values =
          m_model.buffers[size_t(valueView.buffer)].data.data() + valueView.byteOffset + sparse.values.byteOffset;
      const size_t indexSize = componentSize(sparse.indices.componentType);
      for (size_t s = 0; s < size_t(sparse.count); ++s) {
        const uint32_t target = readUnsigned(indices + s * indexSize, sparse.indices.componentType);
        if (target >= accessor.count)
          fail(fmt::format("accessor {} sparse index {} >= count {}", accessorIndex, target, accessor.count));
        out[target] = readUnsigned(values + s * size, accessor.componentType);
      }
    }
    return out;
  }

  // Checks an attribute accessor's type, component type and element count.
  void checkAttribute(size_t mesh, size_t primitive, const std::string& name, int accessorIndex, int type,
                      bool allowNormalizedIntegers, size_t expectedCount) const {
    const tinygltf::Accessor& accessor = m_model.accessors[size_t(accessorIndex)];
    if (accessor.type != type)
      fail(fmt::format("mesh {} primitive {}: {} accessor {} must be {} (got {})", mesh, primitive, name,
                       accessorIndex, typeName(type), typeName(accessor.type)));
    const bool isFloat = accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool isUnsignedInt = accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (!isFloat && (isUnsignedInt || !(m_quantized || (allowNormalizedIntegers && accessor.normalized))))
      fail(fmt::format("mesh {} primitive {}: {} accessor {} has unsupported componentType {}", mesh, primitive,
                       name, accessorIndex, accessor.componentType));
    if (expectedCount != 0 && accessor.count != expectedCount)
      fail(fmt::format("mesh {} primitive {}: {} accessor {} has {} elements, POSITION has {}", mesh, primitive,
                       name, accessorIndex, accessor.count, expectedCount));
  }

  // ---- Materials and textures ----------------------------------------------------------------
  void convertMaterials() {
    bool warnedBlend = false;
    for (size_t i = 0; i < m_model.materials.size(); ++i) {
      const tinygltf::Material& source = m_model.materials[i];
      const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
      Material material = defaultMaterial();
      material.baseColorFactor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2],
                                           pbr.baseColorFactor[3]);
      if (source.emissiveFactor.size() == 3)
        material.emissiveFactor = glm::vec3(source.emissiveFactor[0], source.emissiveFactor[1], source.emissiveFactor[2]);
      material.metallicFactor = std::clamp(static_cast<float>(pbr.metallicFactor), 0.0f, 1.0f);
      material.roughnessFactor = std::clamp(static_cast<float>(pbr.roughnessFactor), 0.0f, 1.0f);
      material.normalScale = static_cast<float>(source.normalTexture.scale);
      material.alphaCutoff = static_cast<float>(source.alphaCutoff);
      material.doubleSided = source.doubleSided ? 1u : 0u;
      auto strength = source.extensions.find("KHR_materials_emissive_strength");
      if (strength != source.extensions.end() && strength->second.IsObject() &&
          strength->second.Has("emissiveStrength") && strength->second.Get("emissiveStrength").IsNumber()) {
        const double value = strength->second.Get("emissiveStrength").GetNumberAsDouble();
        if (!finiteFloat(value) || value < 0.0)
          fail(fmt::format("material {} has an invalid emissiveStrength {} (must be >= 0 and finite as a float)", i,
                           value));
        material.emissiveStrength = static_cast<float>(value);
        // Scene emission is emissiveFactor * emissiveStrength (collectEmissiveTriangles).
        for (int c = 0; c < 3; ++c) {
          if (!std::isfinite(material.emissiveFactor[c] * material.emissiveStrength))
            fail(fmt::format("material {}: emissiveFactor times emissiveStrength overflows a float", i));
        }
      }
      if (source.alphaMode == "MASK") {
        material.alphaMode = shared::kAlphaMask;
      } else if (source.alphaMode == "BLEND") {
        material.alphaMode = shared::kAlphaBlend;
        if (!warnedBlend) warn("alphaMode BLEND is rendered as opaque");
        warnedBlend = true;
      } else if (source.alphaMode != "OPAQUE" && !source.alphaMode.empty()) {
        warn(fmt::format("material {} has unknown alphaMode '{}'; treated as OPAQUE", i, source.alphaMode));
      }
      material.baseColorTexture = textureFor(pbr.baseColorTexture, true, i);
      material.metallicRoughnessTexture = textureFor(pbr.metallicRoughnessTexture, false, i);
      material.emissiveTexture = textureFor(source.emissiveTexture, true, i);
      material.normalTexture = textureFor(source.normalTexture.index, source.normalTexture.texCoord,
                                          source.normalTexture.extensions, false, i);
      m_scene.materials.push_back(material);
    }
  }

  int textureFor(const tinygltf::TextureInfo& info, bool srgb, size_t material) {
    return textureFor(info.index, info.texCoord, info.extensions, srgb, material);
  }

  // One scene Texture per (glTF texture, colour space); kNoTexture when the image is unusable.
  int textureFor(int index, int texCoord, const tinygltf::ExtensionMap& extensions, bool srgb, size_t material) {
    if (index < 0) return shared::kNoTexture;
    if (texCoord != 0) warn(fmt::format("material {} uses TEXCOORD_{}; TEXCOORD_0 is used instead", material, texCoord));
    if (extensions.count("KHR_texture_transform"))
      warn(fmt::format("material {}: KHR_texture_transform is not supported; ignored", material));
    const auto key = std::make_pair(index, srgb);
    if (auto it = m_textureMap.find(key); it != m_textureMap.end()) return it->second;
    int result = shared::kNoTexture;
    const tinygltf::Texture& source = m_model.textures[size_t(index)];
    if (source.source < 0) {
      warn(fmt::format("texture {} has no image this loader can read; ignored", index));
    } else if (const DecodedImage* image = decodedImage(source.source)) {
      Texture texture;
      texture.name = !source.name.empty() ? source.name : image->name;
      texture.width = image->width;
      texture.height = image->height;
      texture.rgba8 = image->rgba8;
      texture.srgb = srgb;
      texture.sampler = samplerFor(source.sampler);
      result = static_cast<int>(m_scene.textures.size());
      m_scene.textures.push_back(std::move(texture));
    }
    m_textureMap[key] = result;
    return result;
  }

  struct DecodedImage {
    std::string name;
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba8;
  };

  // Decodes a glTF image to RGBA8 once; nullptr (and a warning) when it is missing or unreadable.
  // PNG and JPEG only, told apart by their signatures (core/image_decode.h).
  const DecodedImage* decodedImage(int index) {
    if (auto it = m_images.find(index); it != m_images.end()) return it->second ? &*it->second : nullptr;
    const tinygltf::Image& image = m_model.images[size_t(index)];
    const std::string label = image.name.empty() ? (image.uri.empty() ? fmt::format("image {}", index)
                                                                       : fmt::format("image {} ({})", index, image.uri))
                                                 : fmt::format("image {} ({})", index, image.name);
    std::string problem;
    const unsigned char* bytes = nullptr;
    size_t size = 0;
    std::vector<unsigned char> fileBytes;
    if (image.bufferView >= 0) {
      const tinygltf::BufferView& view = m_model.bufferViews[size_t(image.bufferView)];
      bytes = m_model.buffers[size_t(view.buffer)].data.data() + view.byteOffset;
      size = view.byteLength;
    } else if (auto data = m_dataUriImages.find(index); data != m_dataUriImages.end()) {
      bytes = data->second.data();
      size = data->second.size();
    } else if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) {
      if (!m_sandbox.read(percentDecode(image.uri), m_options.maxImageFileBytes, fileBytes, problem)) {
        if (problem == std::strerror(ENOENT)) problem = "file not found";
      } else {
        bytes = fileBytes.data();
        size = fileBytes.size();
      }
    } else {
      problem = "unsupported data URI (glTF images are image/png or image/jpeg)";
    }
    std::optional<DecodedImage> decoded;
    if (bytes && problem.empty()) {
      DecodedImage8 pixels;
      if (decodeImageRgba8(bytes, size, m_options.imageLimits, pixels, problem)) {
        decoded.emplace();
        decoded->name = image.name.empty() ? image.uri : image.name;
        decoded->width = pixels.width;
        decoded->height = pixels.height;
        decoded->rgba8 = std::move(pixels.rgba);
      }
    }
    if (!decoded)
      warn(fmt::format("{} could not be loaded ({}); its textures are ignored", label,
                       problem.empty() ? "no decodable data" : firstLine(problem)));
    auto [it, inserted] = m_images.emplace(index, std::move(decoded));
    (void)inserted;
    return it->second ? &*it->second : nullptr;
  }

  uint32_t samplerFor(int index) {
    Sampler sampler;  // default: repeat, linear
    if (index >= 0) {
      const tinygltf::Sampler& source = m_model.samplers[size_t(index)];
      auto wrap = [](int mode) {
        switch (mode) {
          case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Sampler::Wrap::ClampToEdge;
          case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Sampler::Wrap::MirroredRepeat;
          default: return Sampler::Wrap::Repeat;
        }
      };
      auto filter = [](int mode) {
        switch (mode) {
          case TINYGLTF_TEXTURE_FILTER_NEAREST:
          case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
          case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: return Sampler::Filter::Nearest;
          default: return Sampler::Filter::Linear;  // LINEAR*, or not given
        }
      };
      sampler.wrapS = wrap(source.wrapS);
      sampler.wrapT = wrap(source.wrapT);
      sampler.magFilter = filter(source.magFilter);
      sampler.minFilter = filter(source.minFilter);
    }
    auto it = std::find(m_scene.samplers.begin(), m_scene.samplers.end(), sampler);
    if (it != m_scene.samplers.end()) return static_cast<uint32_t>(it - m_scene.samplers.begin());
    m_scene.samplers.push_back(sampler);
    return static_cast<uint32_t>(m_scene.samplers.size() - 1);
  }

  uint32_t defaultMaterialIndex() {
    if (!m_defaultMaterial) {
      m_defaultMaterial = static_cast<uint32_t>(m_model.materials.size());
      m_needsDefaultMaterial = true;
    }
    return *m_defaultMaterial;
  }

  void finishMaterials() {
    if (m_needsDefaultMaterial) m_scene.materials.push_back(defaultMaterial());
  }

  // ---- Meshes --------------------------------------------------------------------------------
  void convertMeshes() {
    m_scene.meshes.resize(m_model.meshes.size());
    for (size_t m = 0; m < m_model.meshes.size(); ++m) {
      const tinygltf::Mesh& source = m_model.meshes[m];
      Mesh& mesh = m_scene.meshes[m];
      mesh.name = source.name.empty() ? fmt::format("mesh {}", m) : source.name;
      for (size_t p = 0; p < source.primitives.size(); ++p) {
        std::optional<Primitive> primitive = convertPrimitive(m, p);
        if (primitive) {
          mesh.primitives.push_back(std::move(*primitive));
        } else {
          ++m_skippedPrimitives;
        }
      }
    }
  }

  std::optional<Primitive> convertPrimitive(size_t m, size_t p) {
    const tinygltf::Primitive& source = m_model.meshes[m].primitives[p];
    const int mode = source.mode < 0 ? TINYGLTF_MODE_TRIANGLES : source.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      static const char* const kModeNames[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
      warn(fmt::format("mesh {} primitive {}: mode {} is not rendered; skipped", m, p, kModeNames[mode]));
      return std::nullopt;
    }
    auto attribute = [&](const char* name) {
      auto it = source.attributes.find(name);
      return it == source.attributes.end() ? -1 : it->second;
    };
    const int positionAccessor = attribute("POSITION");
    if (positionAccessor < 0) fail(fmt::format("mesh {} primitive {} has no POSITION attribute", m, p));
    checkAttribute(m, p, "POSITION", positionAccessor, TINYGLTF_TYPE_VEC3, false, 0);
    const size_t vertexCount = m_model.accessors[size_t(positionAccessor)].count;
    const int normalAccessor = attribute("NORMAL");
    const int tangentAccessor = attribute("TANGENT");
    const int uvAccessor = attribute("TEXCOORD_0");
    if (normalAccessor >= 0) checkAttribute(m, p, "NORMAL", normalAccessor, TINYGLTF_TYPE_VEC3, false, vertexCount);
    if (tangentAccessor >= 0) checkAttribute(m, p, "TANGENT", tangentAccessor, TINYGLTF_TYPE_VEC4, false, vertexCount);
    if (uvAccessor >= 0) checkAttribute(m, p, "TEXCOORD_0", uvAccessor, TINYGLTF_TYPE_VEC2, true, vertexCount);
    if (!source.targets.empty()) warn(fmt::format("mesh {} primitive {}: morph targets are ignored", m, p));

    // Indices, as a triangle list.
    std::vector<uint32_t> indices;
    if (source.indices >= 0) {
      const tinygltf::Accessor& accessor = m_model.accessors[size_t(source.indices)];
      const int type = accessor.componentType;
      if (accessor.type != TINYGLTF_TYPE_SCALAR ||
          (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
           type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        fail(fmt::format("mesh {} primitive {}: index accessor {} must be SCALAR unsigned byte/short/int", m, p,
                         source.indices));
      chargeGeometry(uint64_t(accessor.count) * sizeof(uint32_t), m, p);
      indices = readIndices(source.indices);
      for (uint32_t index : indices) {
        if (index >= vertexCount)
          fail(fmt::format("mesh {} primitive {}: index {} >= vertex count {} (accessor {})", m, p, index,
                           vertexCount, source.indices));
      }
    } else {
      chargeGeometry(uint64_t(vertexCount) * sizeof(uint32_t), m, p);
      indices.resize(vertexCount);
      for (size_t i = 0; i < vertexCount; ++i) indices[i] = static_cast<uint32_t>(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN) {
      if (indices.size() > 2) chargeGeometry(uint64_t(indices.size() - 2) * 3 * sizeof(uint32_t), m, p);
      std::vector<uint32_t> list;
      for (size_t i = 2; i < indices.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
          list.insert(list.end(), {indices[0], indices[i - 1], indices[i]});
        } else if (i % 2 == 0) {
          list.insert(list.end(), {indices[i - 2], indices[i - 1], indices[i]});
        } else {
          list.insert(list.end(), {indices[i - 1], indices[i - 2], indices[i]});
        }
      }
      indices.swap(list);
    }
    if (indices.size() % 3 != 0) {
      warn(fmt::format("mesh {} primitive {}: {} indices is not a multiple of 3; the rest is dropped", m, p,
                       indices.size()));
      indices.resize(indices.size() / 3 * 3);
    }
    if (indices.empty()) {
      warn(fmt::format("mesh {} primitive {} has no triangles; skipped", m, p));
      return std::nullopt;
    }

    // The attribute arrays read below (12 floats a vertex at most) and the vertices made.
    const uint64_t outputVertices = normalAccessor >= 0 ? vertexCount : indices.size();
    chargeGeometry(uint64_t(vertexCount) * 12 * sizeof(float) + outputVertices * sizeof(Vertex) +
                       uint64_t(indices.size()) * sizeof(uint32_t),
                   m, p);
    const std::vector<float> positions = readFloats(positionAccessor, 3);
    for (float value : positions) {
      if (!std::isfinite(value)) fail(fmt::format("mesh {} primitive {}: non-finite vertex position", m, p));
    }
    const std::vector<float> normals = normalAccessor >= 0 ? readFloats(normalAccessor, 3) : std::vector<float>();
    const std::vector<float> tangents = tangentAccessor >= 0 ? readFloats(tangentAccessor, 4) : std::vector<float>();
    const std::vector<float> uvs = uvAccessor >= 0 ? readFloats(uvAccessor, 2) : std::vector<float>();
    for (float value : uvs) {
      if (!std::isfinite(value)) fail(fmt::format("mesh {} primitive {}: non-finite TEXCOORD_0", m, p));
    }

    Primitive primitive;
    primitive.material = source.material >= 0 ? static_cast<uint32_t>(source.material) : defaultMaterialIndex();
    auto vertexAt = [&](size_t i) {
      Vertex vertex;
      vertex.position = glm::vec3(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
      vertex.normal = normals.empty() ? glm::vec3(0.0f) : glm::vec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
      vertex.tangent = tangents.empty() ? glm::vec4(0.0f)
                                        : glm::vec4(tangents[4 * i], tangents[4 * i + 1], tangents[4 * i + 2],
                                                    tangents[4 * i + 3] < 0.0f ? -1.0f : 1.0f);
      vertex.uv = uvs.empty() ? glm::vec2(0.0f) : glm::vec2(uvs[2 * i], uvs[2 * i + 1]);
      return vertex;
    };
    if (!normals.empty()) {
      primitive.vertices.resize(vertexCount);
      for (size_t i = 0; i < vertexCount; ++i) primitive.vertices[i] = vertexAt(i);
      primitive.indices = std::move(indices);
    } else {
      // Flat normals (glTF: "client implementations MUST calculate flat normals"): un-index so
      // each triangle has its own three vertices carrying the face normal.
      primitive.vertices.resize(indices.size());
      primitive.indices.resize(indices.size());
      for (size_t t = 0; t < indices.size(); t += 3) {
        for (size_t k = 0; k < 3; ++k) {
          primitive.vertices[t + k] = vertexAt(indices[t + k]);
          primitive.indices[t + k] = static_cast<uint32_t>(t + k);
        }
        const glm::vec3 faceNormal =
            glm::cross(primitive.vertices[t + 1].position - primitive.vertices[t].position,
                       primitive.vertices[t + 2].position - primitive.vertices[t].position);
        const float length = glm::length(faceNormal);
        for (size_t k = 0; k < 3; ++k)
          primitive.vertices[t + k].normal = length > 0.0f ? faceNormal / length : glm::vec3(0, 0, 1);
      }
    }
    // Unit normals; unit tangents orthogonal to them.
    bool tangentsValid = !tangents.empty();
    for (Vertex& vertex : primitive.vertices) {
      const float length = glm::length(vertex.normal);
      vertex.normal = length > 0.0f && std::isfinite(length) ? vertex.normal / length : glm::vec3(0, 0, 1);
      if (tangentsValid) {
        glm::vec3 t = glm::vec3(vertex.tangent);
        t -= vertex.normal * glm::dot(vertex.normal, t);
        const float tangentLength = glm::length(t);
        t = tangentLength > 1e-12f && std::isfinite(tangentLength) ? t / tangentLength : anyPerpendicular(vertex.normal);
        vertex.tangent = glm::vec4(t, vertex.tangent.w);
      }
    }
    const bool hasNormalMap = source.material >= 0 && m_scene.materials[size_t(source.material)].normalTexture >= 0;
    if (!tangentsValid) {
      if (hasNormalMap && !uvs.empty()) {
        generateTangents(primitive);
      } else {
        for (Vertex& vertex : primitive.vertices) vertex.tangent = glm::vec4(anyPerpendicular(vertex.normal), 1.0f);
      }
    }
    return primitive;
  }

  // Counts `bytes` of geometry against the budget before they are allocated.
  void chargeGeometry(uint64_t bytes, size_t mesh, size_t primitive) {
    const uint64_t budget = kExpansionSlack + kExpansionFactor * m_inputBytes;
    m_outputBytes += bytes;
    if (m_outputBytes > budget)
      fail(fmt::format("mesh {} primitive {}: the geometry grows past {} MiB, {} times the file's size plus {} MiB "
                       "(data reused by many primitives?)",
                       mesh, primitive, budget >> 20, kExpansionFactor, kExpansionSlack >> 20));
  }

  // After the traversal: the emissive triangles collectEmissiveTriangles will make (one per
  // instance of each emissive triangle) stay within the budget, and the world-space extent of
  // the scene is finite (finite positions times finite transforms can still overflow a float).
  void checkSceneExtent() {
    uint64_t emissive = 0;
    for (const Instance& instance : m_scene.instances) {
      for (const Primitive& primitive : m_scene.meshes[instance.mesh].primitives) {
        const Material& material = m_scene.materials[primitive.material];
        if (glm::any(glm::greaterThan(material.emissiveFactor * material.emissiveStrength, glm::vec3(0.0f))))
          emissive += primitive.triangleCount();
      }
    }
    const uint64_t budget = kExpansionSlack + kExpansionFactor * m_inputBytes;
    if (m_outputBytes + emissive * sizeof(EmissiveTriangle) > budget)
      fail(fmt::format("{} emissive triangles over all instances: more than the {} MiB geometry budget", emissive,
                       budget >> 20));
    const Bounds bounds = m_scene.bounds();
    const glm::vec3 extent = bounds.extent();
    if (!std::isfinite(extent.x) || !std::isfinite(extent.y) || !std::isfinite(extent.z))
      fail("the scene's world-space extent is not finite (positions times node transforms overflow a float)");
  }

  // ---- Nodes ---------------------------------------------------------------------------------
  static glm::mat4 localTransform(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) {
      float values[16];
      for (int i = 0; i < 16; ++i) values[i] = static_cast<float>(node.matrix[size_t(i)]);
      return glm::make_mat4(values);  // glTF matrices are column-major, like glm
    }
    glm::mat4 transform(1.0f);
    if (node.translation.size() == 3)
      transform = glm::translate(transform, glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4) {
      const glm::quat rotation(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                               static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
      const float length = glm::length(rotation);
      if (length > 0.0f) transform *= glm::mat4_cast(rotation / length);
    }
    if (node.scale.size() == 3) transform = glm::scale(transform, glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
    return transform;
  }

  std::string nodeName(size_t index) const {
    const std::string& name = m_model.nodes[index].name;
    return name.empty() ? fmt::format("node {}", index) : name;
  }

  // Depth-first, pre-order, children in file order (nodes were checked acyclic, one parent each).
  void traverseNodes() {
    std::vector<int> roots;
    if (!m_model.scenes.empty()) {
      const size_t sceneIndex = m_model.defaultScene >= 0 ? size_t(m_model.defaultScene) : 0;
      roots = m_model.scenes[sceneIndex].nodes;
    } else {
      std::vector<bool> isChild(m_model.nodes.size(), false);
      for (const tinygltf::Node& node : m_model.nodes) {
        for (int child : node.children) isChild[size_t(child)] = true;
      }
      for (size_t i = 0; i < m_model.nodes.size(); ++i) {
        if (!isChild[i]) roots.push_back(static_cast<int>(i));
      }
    }
    struct CameraEntry {
      int gltfCamera;
      Camera camera;
    };
    std::vector<CameraEntry> cameras;
    std::vector<std::pair<size_t, glm::mat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(size_t(*it), glm::mat4(1.0f));
    while (!stack.empty()) {
      const auto [index, parentWorld] = stack.back();
      stack.pop_back();
      const tinygltf::Node& node = m_model.nodes[index];
      const glm::mat4 world = parentWorld * localTransform(node);
      for (int c = 0; c < 16; ++c) {
        if (!std::isfinite(world[c / 4][c % 4])) fail(fmt::format("node {} world transform is not finite", index));
      }
      if (node.mesh >= 0 && !m_scene.meshes[size_t(node.mesh)].primitives.empty()) {
        Instance instance;
        instance.name = nodeName(index);
        instance.mesh = static_cast<uint32_t>(node.mesh);
        instance.worldFromObject = world;
        m_scene.instances.push_back(instance);
      }
      if (node.camera >= 0) cameras.push_back({node.camera, makeCamera(size_t(node.camera), world)});
      if (const int light = nodeLight(node); light >= 0) addLight(size_t(light), world, index);
      for (auto child = node.children.rbegin(); child != node.children.rend(); ++child)
        stack.emplace_back(size_t(*child), world);
    }
    // Scene::cameras: ordered by glTF camera index, then by traversal order (a camera used by
    // two nodes appears twice), so cameras[0] is glTF camera 0 as the reference renders use it.
    std::stable_sort(cameras.begin(), cameras.end(),
                     [](const CameraEntry& a, const CameraEntry& b) { return a.gltfCamera < b.gltfCamera; });
    for (CameraEntry& entry : cameras) m_scene.cameras.push_back(std::move(entry.camera));
  }

  Camera makeCamera(size_t index, const glm::mat4& world) const {
    const tinygltf::Camera& source = m_model.cameras[index];
    Camera camera;
    camera.name = source.name.empty() ? fmt::format("camera {}", index) : source.name;
    camera.position = glm::vec3(world[3]);
    const glm::mat3 basis(world);
    camera.forward = glm::normalize(basis * glm::vec3(0, 0, -1));
    glm::vec3 up = basis * glm::vec3(0, 1, 0);
    up -= camera.forward * glm::dot(camera.forward, up);
    camera.up = glm::length(up) > 1e-12f ? glm::normalize(up) : anyPerpendicular(camera.forward);
    if (!std::isfinite(camera.forward.x + camera.forward.y + camera.forward.z))
      fail(fmt::format("camera {} has a degenerate node transform", index));
    if (source.type == "orthographic") {
      camera.orthographic = true;
      camera.xmag = static_cast<float>(std::abs(source.orthographic.xmag));
      camera.ymag = static_cast<float>(std::abs(source.orthographic.ymag));
      camera.znear = static_cast<float>(source.orthographic.znear);
      camera.zfar = static_cast<float>(source.orthographic.zfar);
      camera.aspect = camera.xmag / camera.ymag;
    } else {
      camera.yfov = static_cast<float>(source.perspective.yfov);
      camera.aspect = static_cast<float>(source.perspective.aspectRatio);
      camera.znear = static_cast<float>(source.perspective.znear);
      camera.zfar = static_cast<float>(source.perspective.zfar);
    }
    return camera;
  }

  void addLight(size_t index, const glm::mat4& world, size_t node) {
    const tinygltf::Light& source = m_model.lights[index];
    PunctualLight light;
    if (source.type == "point") {
      light.type = PunctualLight::Type::Point;
    } else if (source.type == "spot") {
      light.type = PunctualLight::Type::Spot;
    } else if (source.type == "directional") {
      light.type = PunctualLight::Type::Directional;
    } else {
      warn(fmt::format("light {} has unknown type '{}'; skipped", index, source.type));
      return;
    }
    light.name = !source.name.empty() ? source.name : nodeName(node);
    light.position = glm::vec3(world[3]);
    const glm::vec3 direction = glm::mat3(world) * glm::vec3(0, 0, -1);
    light.direction = glm::length(direction) > 0.0f ? glm::normalize(direction) : glm::vec3(0, 0, -1);
    if (source.color.size() == 3) light.color = glm::vec3(source.color[0], source.color[1], source.color[2]);
    light.intensity = static_cast<float>(source.intensity);
    light.range = static_cast<float>(source.range);
    light.innerConeAngle = static_cast<float>(source.spot.innerConeAngle);
    light.outerConeAngle = static_cast<float>(source.spot.outerConeAngle);
    if (light.type == PunctualLight::Type::Spot) {
      const float halfPi = 1.5707964f;
      if (!(light.innerConeAngle >= 0.0f && light.innerConeAngle < light.outerConeAngle &&
            light.outerConeAngle <= halfPi)) {
        warn(fmt::format("light {} has invalid cone angles (need 0 <= inner < outer <= pi/2); clamped", index));
        light.outerConeAngle = std::clamp(light.outerConeAngle, 1e-4f, halfPi);
        light.innerConeAngle = std::clamp(light.innerConeAngle, 0.0f, light.outerConeAngle * 0.999f);
      }
    }
    m_scene.punctualLights.push_back(light);
  }

  std::string m_source;     // Scene::source
  std::string m_fileName;   // prefix of every message
  std::vector<unsigned char> m_bytes;  // the file, until parse() is done with it
  bool m_binaryByName = false;         // the name ends in .glb
  const LoadOptions& m_options;
  FileSandbox m_sandbox;
  uint64_t m_inputBytes = 0;     // the file and its external buffers
  uint64_t m_outputBytes = 0;    // geometry made so far (chargeGeometry)
  std::map<int, std::vector<unsigned char>> m_dataUriImages;  // encoded bytes of data-URI images
  tinygltf::Model m_model;
  Scene m_scene;
  bool m_quantized = false;  // KHR_mesh_quantization: integer positions/normals allowed
  size_t m_skippedPrimitives = 0;
  std::optional<uint32_t> m_defaultMaterial;
  bool m_needsDefaultMaterial = false;
  std::map<std::pair<int, bool>, int> m_textureMap;       // (glTF texture, sRGB) -> Scene texture
  std::map<int, std::optional<DecodedImage>> m_images;    // glTF image -> RGBA8 (nullopt: unusable)
};

}  // namespace

namespace {

Scene loadGltfBytes(std::vector<unsigned char> bytes, const std::string& source, const std::string& fileName,
                    const fs::path& baseDir, bool binaryByName, const LoadOptions& options) {
  Scene scene;
  try {
    scene = GltfLoader(std::move(bytes), source, fileName, baseDir.empty() ? fs::path(".") : baseDir, binaryByName,
                       options)
                .load();
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(fileName + ": out of memory while loading");
  } catch (const std::exception& e) {
    throw Error(fileName + ": " + firstLine(e.what()));
  }
  if (options.sortTriangles) sortTrianglesMorton(scene);
  collectEmissiveTriangles(scene);
  return scene;
}

}  // namespace

Scene loadGltf(const std::string& path, const LoadOptions& options) {
  const std::string fileName = fs::path(path).filename().string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(fileName + ": file not found");
  std::vector<unsigned char> bytes;
  std::string why;
  if (!readRegularFile(path, options.maxFileBytes, bytes, why)) throw Error(fileName + ": cannot read the file (" + why + ")");
  const bool binaryByName = lowercase(fs::path(path).extension().string()) == ".glb";
  return loadGltfBytes(std::move(bytes), path, fileName, fs::path(path).parent_path(), binaryByName, options);
}

Scene loadGltfFromMemory(const unsigned char* data, size_t size, const std::string& name, const std::string& baseDir,
                         const LoadOptions& options) {
  const bool binaryByName = lowercase(fs::path(name).extension().string()) == ".glb";
  return loadGltfBytes(std::vector<unsigned char>(data, data + size), name, name, fs::path(baseDir), binaryByName,
                       options);
}

}  // namespace restir::scene
