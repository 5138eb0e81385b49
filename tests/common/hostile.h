// Building blocks of the hostile-input tests: a scratch folder per test, a valid one-quad glTF
// to break one thing in, GLB framing, base64, and a guard that kills a test that hangs.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace restir::test {

// A fresh folder under the system temp folder, removed with its contents afterwards.
class ScratchFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    m_dir = std::filesystem::temp_directory_path() / ("restir_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(m_dir);
    std::filesystem::create_directories(m_dir);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(m_dir, ec);
  }
  std::filesystem::path path(const std::string& name) const { return m_dir / name; }
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path(name);
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string write(const std::string& name, const std::vector<unsigned char>& bytes) const {
    return write(name, std::string(bytes.begin(), bytes.end()));
  }
  // Files in the folder whose name contains `part` (left-over temporaries).
  size_t filesContaining(const std::string& part) const {
    size_t count = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(m_dir))
      count += entry.path().filename().string().find(part) != std::string::npos;
    return count;
  }

  std::filesystem::path m_dir;
};

// Kills the test program if the enclosed code runs longer than `seconds` (SIGALRM): a hang on
// a FIFO or an endless device fails the test instead of stalling the suite.
class HangGuard {
 public:
  explicit HangGuard(unsigned seconds = 30) { ::alarm(seconds); }
  ~HangGuard() { ::alarm(0); }
  HangGuard(const HangGuard&) = delete;
  HangGuard& operator=(const HangGuard&) = delete;
};

inline std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t a = bytes[i], b = i + 1 < bytes.size() ? bytes[i + 1] : 0, c = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const uint32_t triple = a << 16 | b << 8 | c;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

inline std::string dataUri(const std::vector<unsigned char>& bytes,
                           const std::string& mime = "application/octet-stream") {
  return "data:" + mime + ";base64," + base64(bytes);
}

template <typename T>
void appendPod(std::vector<unsigned char>& out, const T& value) {
  const auto* p = reinterpret_cast<const unsigned char*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

// The unit quad's buffer: 4 float VEC3 positions (48 bytes), then 6 unsigned-short indices.
inline std::vector<unsigned char> quadBin() {
  std::vector<unsigned char> bin;
  const float positions[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  for (float v : positions) appendPod(bin, v);
  for (uint16_t i : {0, 1, 2, 0, 2, 3}) appendPod(bin, i);
  return bin;
}

// A valid glTF of one quad (the shape tests/data/make_test_scenes.py's base_quad has), its
// buffer embedded as a data URI unless `bufferUri` names a file.
inline nlohmann::json quadGltf(const std::string& bufferUri = "") {
  nlohmann::json gltf = nlohmann::json::parse(R"({
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
      {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    "bufferViews": [
      {"buffer": 0, "byteOffset": 0, "byteLength": 48},
      {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
    "buffers": [{"byteLength": 60}]
  })");
  gltf["buffers"][0]["uri"] = bufferUri.empty() ? dataUri(quadBin()) : bufferUri;
  return gltf;
}

// GLB framing of a JSON document and an optional BIN chunk (both padded to 4 bytes).
inline std::vector<unsigned char> glb(const std::string& json, std::vector<unsigned char> bin = {}) {
  std::string text = json;
  while (text.size() % 4) text += ' ';
  while (bin.size() % 4) bin.push_back(0);
  std::vector<unsigned char> body;
  appendPod(body, uint32_t(text.size()));
  appendPod(body, uint32_t(0x4E4F534Au));
  body.insert(body.end(), text.begin(), text.end());
  if (!bin.empty()) {
    appendPod(body, uint32_t(bin.size()));
    appendPod(body, uint32_t(0x004E4942u));
    body.insert(body.end(), bin.begin(), bin.end());
  }
  std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
  appendPod(out, uint32_t(2));
  appendPod(out, uint32_t(12 + body.size()));
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

}  // namespace restir::test
