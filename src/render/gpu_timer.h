// GPU timestamps around each pass of a frame, collected into per-pass histories (milliseconds).
#pragma once

#include <string>
#include <vector>

#include "core/stats.h"
#include "vk/context.h"

namespace restir::render {

class GpuTimer {
 public:
  explicit GpuTimer(const vk::Context& ctx, uint32_t maxScopes = 32);
  ~GpuTimer();
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  void beginFrame(VkCommandBuffer cmd);  // resets the queries of this frame
  void begin(VkCommandBuffer cmd, const std::string& name);
  void end(VkCommandBuffer cmd);
  // After the frame's work completed: appends each scope's time to its history.
  void collect();

  // A timestamp pair around a scope's lifetime: `auto t = timer.scope(cmd, "initial");`.
  class Scope {
   public:
    Scope(GpuTimer& timer, VkCommandBuffer cmd, const std::string& name) : m_timer(timer), m_cmd(cmd) {
      m_timer.begin(cmd, name);
    }
    ~Scope() { m_timer.end(m_cmd); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    GpuTimer& m_timer;
    VkCommandBuffer m_cmd;
  };
  [[nodiscard]] Scope scope(VkCommandBuffer cmd, const std::string& name) { return Scope(*this, cmd, name); }

  const std::vector<PassTiming>& history() const { return m_history; }
  void clearHistory() { m_history.clear(); }

 private:
  const vk::Context& m_ctx;
  VkQueryPool m_pool = VK_NULL_HANDLE;
  uint32_t m_maxScopes;
  std::vector<std::string> m_scopes;  // this frame's, in order
  bool m_open = false;
  std::vector<PassTiming> m_history;
};

}  // namespace restir::render
