// Timestamp queries: two per scope, read back after the frame's fence.
#include "render/gpu_timer.h"

#include <algorithm>

#include "core/error.h"
#include "vk/check.h"

namespace restir::render {

GpuTimer::GpuTimer(const vk::Context& ctx, uint32_t maxScopes, size_t maxHistoryFrames)
    : m_ctx(ctx), m_maxScopes(maxScopes), m_maxHistoryFrames(std::max<size_t>(maxHistoryFrames, 1)) {
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = 2 * maxScopes;
  vk::check(vkCreateQueryPool(ctx.device(), &info, nullptr, &m_pool), "vkCreateQueryPool");
}

GpuTimer::~GpuTimer() { vkDestroyQueryPool(m_ctx.device(), m_pool, nullptr); }

void GpuTimer::beginFrame(VkCommandBuffer cmd) {
  vkCmdResetQueryPool(cmd, m_pool, 0, 2 * m_maxScopes);
  m_scopes.clear();
  m_open = false;
}

void GpuTimer::begin(VkCommandBuffer cmd, const std::string& name) {
  if (m_open) throw Error("GpuTimer: nested scope '" + name + "'");
  if (m_scopes.size() >= m_maxScopes) throw Error("GpuTimer: too many scopes");
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, m_pool, uint32_t(2 * m_scopes.size()));
  m_scopes.push_back(name);
  m_open = true;
}

void GpuTimer::end(VkCommandBuffer cmd) {
  if (!m_open) throw Error("GpuTimer: end without begin");
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, m_pool, uint32_t(2 * m_scopes.size() - 1));
  m_open = false;
}

void GpuTimer::collect() {
  if (m_scopes.empty()) return;
  std::vector<uint64_t> ticks(2 * m_scopes.size());
  vk::check(vkGetQueryPoolResults(m_ctx.device(), m_pool, 0, uint32_t(ticks.size()), ticks.size() * sizeof(uint64_t),
                                  ticks.data(), sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
            "vkGetQueryPoolResults");
  for (size_t i = 0; i < m_scopes.size(); ++i) {
    double ms = double(ticks[2 * i + 1] - ticks[2 * i]) * m_ctx.timestampPeriodNs() * 1e-6;
    auto it = std::find_if(m_history.begin(), m_history.end(),
                           [&](const PassTiming& p) { return p.name == m_scopes[i]; });
    if (it == m_history.end()) {
      std::vector<double> storage;
      if (!m_spare.empty()) {
        storage = std::move(m_spare.back());
        m_spare.pop_back();
      } else {
        // Allocate and touch the whole ring now (resize writes every element), then empty it:
        // the capacity stays, so later samples land in memory that is already resident.
        storage.resize(m_maxHistoryFrames);
        storage.clear();
      }
      m_history.push_back({m_scopes[i], std::move(storage)});
      m_oldest.push_back(0);
      it = m_history.end() - 1;
    }
    std::vector<double>& samples = it->milliseconds;
    if (samples.size() < m_maxHistoryFrames) {
      samples.push_back(ms);
    } else {
      size_t& oldest = m_oldest[size_t(it - m_history.begin())];
      samples[oldest] = ms;
      oldest = (oldest + 1) % m_maxHistoryFrames;
    }
  }
  m_scopes.clear();
}

void GpuTimer::clearHistory() {
  for (PassTiming& pass : m_history) {
    pass.milliseconds.clear();
    m_spare.push_back(std::move(pass.milliseconds));
  }
  m_history.clear();
  m_oldest.clear();
}

}  // namespace restir::render
