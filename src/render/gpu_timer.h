// GPU timestamps around each pass of a frame, collected into per-pass histories (milliseconds)
// of bounded size: a long run (the viewer, a soak) keeps constant memory.
#pragma once

#include <string>
#include <vector>

#include "core/stats.h"
#include "vk/context.h"

namespace restir::render {

class GpuTimer {
 public:
  // Frames of history kept per pass: `restir render --stats` and `restir bench` summarise all
  // frames of runs up to this long. 128 KiB a pass, allocated (and touched) when the pass first
  // appears, so the resident memory does not grow frame by frame.
  static constexpr size_t kMaxHistoryFrames = 16384;

  // maxHistoryFrames: samples kept per pass (kMaxHistoryFrames unless a test wants fewer).
  explicit GpuTimer(const vk::Context& ctx, uint32_t maxScopes = 32, size_t maxHistoryFrames = kMaxHistoryFrames);
  ~GpuTimer();
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  void beginFrame(VkCommandBuffer cmd);  // resets the queries of this frame
  void begin(VkCommandBuffer cmd, const std::string& name);
  void end(VkCommandBuffer cmd);
  // After the frame's work completed: appends each scope's time to its history. A history
  // holds the latest maxHistoryFrames samples: once full, each new sample replaces the oldest
  // (the samples' order is then rotated; the summary statistics do not depend on it).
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
  // Empties the histories; their storage is kept for the passes of the next frames.
  void clearHistory();

 private:
  const vk::Context& m_ctx;
  VkQueryPool m_pool = VK_NULL_HANDLE;
  uint32_t m_maxScopes;
  size_t m_maxHistoryFrames;
  std::vector<std::string> m_scopes;  // this frame's, in order
  bool m_open = false;
  std::vector<PassTiming> m_history;
  std::vector<size_t> m_oldest;              // per history: the sample the next one replaces once full
  std::vector<std::vector<double>> m_spare;  // storage of cleared histories, reused
};

}  // namespace restir::render
