// The common subset of GLSL and C++: macros and types that let one header build for both.
// Included by every header in shaders/shared/. C++ gets the GLSL vocabulary from glm.
#ifndef RESTIR_SHARED_DEFS_H
#define RESTIR_SHARED_DEFS_H

#ifdef __cplusplus
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/packing.hpp>
namespace restir::shared {
// GLSL built-ins by their GLSL names (scalar overloads need these; vectors find glm by ADL).
using glm::abs;
using glm::clamp;
using glm::cross;
using glm::dot;
using glm::floor;
using glm::fract;
using glm::inversesqrt;
using glm::isinf;
using glm::isnan;
using glm::length;
using glm::max;
using glm::min;
using glm::mix;
using glm::normalize;
using glm::pow;
using glm::sign;
using glm::sqrt;
using glm::step;
using std::cos;
using std::exp;
using std::sin;
// Bit casts and packing (GLSL's built-ins of the same names).
using glm::floatBitsToUint;
using glm::uintBitsToFloat;
using glm::packHalf2x16;
using glm::unpackHalf2x16;
using glm::packSnorm2x16;
using glm::unpackSnorm2x16;
using glm::packUnorm2x16;
using glm::unpackUnorm2x16;
using glm::uvec3;
using glm::ivec3;
using glm::mat3;
using glm::mat4;
using glm::vec2;
using glm::vec3;
using glm::vec4;
using glm::ivec2;
using glm::uvec2;
using glm::uvec4;
using uint = uint32_t;
using std::uint64_t;
}  // namespace restir::shared
#define RT_INOUT(T) T&
#define RT_OUT(T) T&
#define RT_FN inline
#define RT_CONST constexpr
#define RT_BEGIN_NAMESPACE namespace restir::shared {
#define RT_END_NAMESPACE }
#else
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define RT_INOUT(T) inout T
#define RT_OUT(T) out T
#define RT_FN
#define RT_CONST const
#define RT_BEGIN_NAMESPACE
#define RT_END_NAMESPACE
#endif

#endif
