// FrameGraph.*: the Renderer's frames are lists of passes in an order where every pass reads only
// what an earlier pass of its frame wrote (render/pass.h declarations), and the checker catches
// an order that breaks it.
#include "gpu_test_util.h"
#include "scene/loader.h"
#include "shared/reservoir.h"

namespace restir::test {
namespace {

using render::FramePassInfo;
using render::Resource;

std::vector<std::string> names(const std::vector<FramePassInfo>& frame) {
  std::vector<std::string> n;
  for (const auto& p : frame) n.push_back(p.name);
  return n;
}

TEST(FrameGraph, FramesListTheirPassesInRecordingOrder) {
  const scene::Scene s = scene::loadScene("builtin:plane");
  render::RendererSettings rs;
  rs.width = 8;
  rs.height = 8;
  render::Renderer r(gpuContext(), s, rs);
  using Frame = render::Renderer::Frame;
  EXPECT_EQ(names(r.frameGraph(Frame::Realtime)), (std::vector<std::string>{"tlas", "gbuffer", "direct lighting", "indirect",
                                                                  "restir gi", "bilateral", "svgf", "composite"}));
  EXPECT_EQ(names(r.frameGraph(Frame::Reference)), (std::vector<std::string>{"tlas", "gbuffer", "reference"}));
  EXPECT_EQ(names(r.frameGraph(Frame::TraceOnly)), (std::vector<std::string>{"tlas", "gbuffer", "trace-only"}));
  for (Frame f : {Frame::Realtime, Frame::Reference, Frame::TraceOnly}) {
    EXPECT_NO_THROW(render::checkFrameOrder(r.frameGraph(f)));
  }
}

TEST(FrameGraph, ReadingBeforeAnyWriteIsAnError) {
  const scene::Scene s = scene::loadScene("builtin:plane");
  render::RendererSettings rs;
  rs.width = 8;
  rs.height = 8;
  render::Renderer r(gpuContext(), s, rs);
  std::vector<FramePassInfo> frame = r.frameGraph(render::Renderer::Frame::Realtime);
  std::swap(frame[2], frame[3]);  // indirect (reads lighting) before direct lighting (writes it)
  EXPECT_THROW(render::checkFrameOrder(frame), Error);
  const std::vector<FramePassInfo> history = {{"a", {{Resource::PrevGBuffer}, {Resource::Color}}}};
  EXPECT_NO_THROW(render::checkFrameOrder(history));  // last frame's G-buffer is always readable
  const std::vector<FramePassInfo> early = {{"b", {{Resource::GBuffer}, {Resource::Color}}},
                                            {"c", {{}, {Resource::GBuffer}}}};
  EXPECT_THROW(render::checkFrameOrder(early), Error);
}

// Every allocation is counted under its category while it lives (vk/memory.h): a Renderer's
// G-buffer holds its packed targets (render::GBuffer::kBytesPerPixel, both frames), the reservoir
// buffer made on the first frame at least the two slices the default plan needs, the categories
// sum to the total, and destroying the Renderer gives back everything it allocated.
TEST(FrameGraph, MemoryIsCountedByCategory) {
  const scene::Scene s = scene::loadScene("builtin:plane");
  render::RendererSettings rs;
  rs.width = 16;
  rs.height = 8;
  const vk::MemoryTracker before = gpuContext().memory();
  {
    render::Renderer r(gpuContext(), s, rs);
    render::FrameInput in;
    in.camera = lookAt({0, 0, 4}, {0, 0, 0}, glm::radians(45.0f));
    in.prevCamera = in.camera;
    r.render(in);
    const vk::MemoryTracker& m = gpuContext().memory();
    auto bytes = [&](vk::MemoryCategory c) { return m.current[size_t(c)] - before.current[size_t(c)]; };
    EXPECT_EQ(bytes(vk::MemoryCategory::GBuffer),
              uint64_t(render::GBuffer::kBytesPerPixel * 16 * 8 + sizeof(shared::FrameConstants)));
    EXPECT_GE(bytes(vk::MemoryCategory::Reservoirs), uint64_t(2 * 16 * 8 * sizeof(shared::PackedReservoir)));
    EXPECT_GT(bytes(vk::MemoryCategory::SceneGeometry), 0u);
    EXPECT_GT(bytes(vk::MemoryCategory::AccelerationStructures), 0u);
    uint64_t sum = 0;
    for (uint64_t c : m.current) sum += c;
    EXPECT_EQ(sum, m.total);
    EXPECT_GE(m.peakTotal, m.total);
  }
  EXPECT_EQ(gpuContext().memory().total, before.total);
}

}  // namespace
}  // namespace restir::test
