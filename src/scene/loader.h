// Scene loading entry points: glTF 2.0 files (.gltf, .glb) and the built-in scenes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/image_decode.h"
#include "scene/scene.h"

namespace restir::scene {

struct LoadOptions {
  uint32_t builtinLights = 0;  // builtin:many-lights: number of emissive triangles (0 = its default)
  bool sortTriangles = true;   // Morton-order the triangles of each primitive (see sortTrianglesMorton)
  // External files (buffer and image URIs, %-decoded) must resolve inside the scene file's
  // folder, symbolic links followed; true (--allow-outside-uris) lifts that, for scenes that
  // share data with others through "../" paths.
  bool allowOutsideUris = false;
  uint64_t maxFileBytes = uint64_t(2) << 30;         // the scene file and each external buffer
  uint64_t maxImageFileBytes = uint64_t(256) << 20;  // each external image file
  ImageLimits imageLimits;                           // decoded texture size (core/image_decode.h)
};

// "builtin:NAME" or a path to a .gltf/.glb. Throws restir::Error("<file>: <problem>") on bad
// input, hostile input included (docs/reliability.md); warnings (missing texture, unsupported
// optional extension) go to Scene::warnings.
Scene loadScene(const std::string& spec, const LoadOptions& options = {});

// What loadGltf produces from a file (every index and byte range is validated first):
// - meshes: one per glTF mesh, in file order; primitives of mode TRIANGLES (strips and fans
//   are converted), POINTS/LINES skipped with a warning. No NORMAL: flat normals (un-indexed).
//   No TANGENT: generated (generateTangents) when the material has a normal map, otherwise an
//   arbitrary unit tangent orthogonal to the normal with w = +1.
// - instances: one per node with a (non-empty) mesh, depth-first pre-order over the default
//   scene (scene 0 without "scene"; all root nodes without "scenes").
// - materials: one per glTF material in file order, then the glTF default material (white,
//   metallic 1, roughness 1) appended when a primitive has none.
// - textures: one per (glTF texture, colour space) referenced by a material: baseColor and
//   emissive are sRGB, metallicRoughness and normal are linear (occlusion is not loaded), so
//   a texture used both ways becomes two. Samplers are deduplicated; no sampler = default.
// - cameras: one per node that references a camera, ordered by glTF camera index and then by
//   traversal order, so cameras[0] is glTF camera 0 (the one the reference renders use).
// - punctualLights: one per node with a KHR_lights_punctual light, in traversal order.
// A file with no triangles at all is an error; emissive triangles are collected at the end.
Scene loadGltf(const std::string& path, const LoadOptions& options = {});

// loadGltf on bytes in memory (the fuzz target): a name ending in .glb, or the GLB magic, means
// binary; `name` prefixes the messages and becomes Scene::source; URIs resolve in `baseDir`.
Scene loadGltfFromMemory(const unsigned char* data, size_t size, const std::string& name, const std::string& baseDir,
                         const LoadOptions& options = {});

// Names accepted after "builtin:".
std::vector<std::string> builtinSceneNames();
Scene makeBuiltinScene(const std::string& name, const LoadOptions& options = {});

// Reorders the triangles of every primitive by the Morton code of their centroids (in the
// primitive's bounding box), so the BVH builder sees spatially coherent input.
void sortTrianglesMorton(Scene& scene);

// Generates per-vertex tangents from UV gradients for primitives whose material has a normal
// map and whose vertices have none: dP/du per triangle, area-weighted per vertex, made
// orthogonal to the normal. w follows the supplied tangents of the glTF sample models:
// w * cross(normal, tangent) points towards decreasing v (image "up", since glTF's uv (0,0)
// is the top-left), so an unmirrored layout gets w = +1 and a mirrored one w = -1.
void generateTangents(Primitive& primitive);

// Rebuilds Scene::emissiveTriangles from the materials and instances (after sorting).
void collectEmissiveTriangles(Scene& scene);

}  // namespace restir::scene
