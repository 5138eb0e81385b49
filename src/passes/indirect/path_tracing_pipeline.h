// The pipeline and push constants the two path-tracing passes share (indirect, reference):
// raygen + bounce and shadow misses + the G-buffer's hit group, over the scene's lights
// (shaders/glsl/path_tracing.glsl).
#pragma once

#include <memory>

#include "passes/indirect/indirect_io.h"
#include "render/pass.h"

namespace restir::passes {

std::unique_ptr<vk::RayTracingPipeline> makePathTracingPipeline(const render::PassResources& resources,
                                                                vk::SpirvCode raygen, VkDescriptorSetLayout passLayout,
                                                                const char* name);
// Constants every path pass needs: lights, source distribution (power when available), lobes.
shared::PathTracingConstants pathTracingConstants(const render::GpuLights& lights, uint32_t lobes);
// The indirect path from each pixel's primary surface (paths of 2+ reflections, the first BRDF
// ray's emission MIS-weighted against the direct pass) for this frame's settings: what
// indirect.rgen and ReSTIR GI's gi_initial.rgen trace, with the same numbers.
shared::PathTracingConstants indirectPathConstants(const render::PassResources& resources,
                                                   const render::FrameContext& frame);

}  // namespace restir::passes
