// A nesting limit for JSON text, checked before a recursive parser (tinygltf's conversion of
// nlohmann::json into tinygltf::Value recurses once per level) can overflow the stack.
// Used by the glTF loader and the camera-path reader.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace restir {

// Deeper than any real glTF (asset JSON nests about 6 levels; `extras` are the user's) and far
// below what overflows an 8 MiB stack, under AddressSanitizer too.
constexpr size_t kMaxJsonDepth = 64;

// "" when the arrays and objects of `text` nest at most `maxDepth` levels; otherwise
// "JSON nests deeper than 64 levels (at byte 1234)". One pass, no allocation: strings (and
// their escapes) are skipped, anything malformed is left to the parser to report.
std::string jsonDepthError(std::string_view text, size_t maxDepth = kMaxJsonDepth);

}  // namespace restir
