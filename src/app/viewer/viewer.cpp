// `restir view`: a GLFW window with a Vulkan swapchain showing the Renderer's output through the
// present pass (presenter.h), with the Dear ImGui settings panel drawn on top. Frames are
// synchronous, as in the Renderer: one frame in flight, the fence waited before the next.
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <utility>

#include <fmt/format.h>

#include "app/scene_setup.h"
#include "app/viewer/fly_camera.h"
#include "app/viewer/presenter.h"
#include "app/viewer/script.h"
#include "app/viewer/settings_panel.h"
#include "app/viewer/swapchain.h"
#include "app/commands.h"
#include "app/settings_io.h"
#include "core/error.h"
#include "core/log.h"
#include "vk/check.h"

namespace restir::app {
namespace {

constexpr const char* kHeadlessHint = "use `restir render` for headless output";

std::string g_glfwError = "no details";

void onGlfwError(int /* code */, const char* description) { g_glfwError = description ? description : "no details"; }

void checkImGuiVk(VkResult result) {
  if (result != VK_SUCCESS) vk::fail(result, "Dear ImGui Vulkan backend");
}

bool hasEnv(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}

// GLFW for the viewer's lifetime; fails with one line when there is no display.
class GlfwSession {
 public:
  GlfwSession() {
    if (!hasEnv("DISPLAY") && !hasEnv("WAYLAND_DISPLAY")) {
      throw Error(fmt::format("view: no display (DISPLAY/WAYLAND_DISPLAY unset); {}", kHeadlessHint));
    }
    glfwSetErrorCallback(onGlfwError);
    if (!glfwInit()) throw Error(fmt::format("view: cannot open the display ({}); {}", g_glfwError, kHeadlessHint));
    if (!glfwVulkanSupported()) {
      glfwTerminate();
      throw Error(fmt::format("view: GLFW finds no Vulkan loader ({})", g_glfwError));
    }
  }
  ~GlfwSession() { glfwTerminate(); }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
};

// How render_command.cpp writes PNGs of each AOV, as present-pass settings and the CPU mapping.
bool isBeauty(render::Aov aov) { return render::isRadianceAov(aov); }

ImageF displayImageOf(render::Aov aov, const ImageF& raw) {
  return isBeauty(aov) || aov == render::Aov::Albedo ? raw : render::displayAov(aov, raw);
}

std::string exrPathFor(const std::string& png) {
  return std::filesystem::path(png).replace_extension(".exr").string();
}

class Viewer {
 public:
  explicit Viewer(const ViewCommandOptions& options);
  ~Viewer() { shutdown(); }
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  int run();

 private:
  void init();
  void shutdown();
  void initImGui();
  // Recreates what depends on the window size or the settings: the swapchain (when asked, or
  // when the framebuffer size changed), then the Renderer and the present images at the
  // swapchain's size. The one place the Renderer is (re)built.
  void rebuild(bool swapchain);

  // One iteration: events, panel, (a new rendered frame,) present. `capture`: also write the
  // window to this PNG (and the linear output beside it). False once the window is closed.
  bool frame(bool renderNew, const std::string& capture = {});
  void renderOne();
  bool present(const std::string& capture);
  void writeCapture(const std::string& path, const vk::Buffer& pixels, VkExtent2D extent, bool bgra);
  // Applies what differs between `before` and m_settings: a new scene (reload), a new size (the
  // window is resized), vsync (the swapchain), the camera speed, the environment's live
  // settings (Renderer::updateEnvironment), the rest live.
  void applySettings(const ViewerSettings& before);
  void applyActions(const PanelActions& actions);
  void reload();
  void handleKey(int key);
  FlyCamera::Input gatherInput(float seconds);
  scene::Camera currentCamera() const;
  PanelInfo panelInfo() const;
  std::string nextScreenshotPath();
  int runScript(const std::vector<ScriptCommand>& commands);
  // Asks the window system for a new size and waits (up to 2 s) until the framebuffer has it.
  void resizeWindow(uint32_t width, uint32_t height);

  static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);
  static void onScroll(GLFWwindow* window, double dx, double dy);

  ViewCommandOptions m_options;
  std::vector<ScriptCommand> m_script;
  std::unique_ptr<GlfwSession> m_glfw;
  Setup m_setup;
  GLFWwindow* m_window = nullptr;
  std::unique_ptr<vk::Context> m_ctx;
  VkSurfaceKHR m_surface = VK_NULL_HANDLE;
  std::unique_ptr<Swapchain> m_swapchain;
  std::unique_ptr<Presenter> m_presenter;
  std::unique_ptr<render::Renderer> m_renderer;
  VkCommandPool m_pool = VK_NULL_HANDLE;
  VkCommandBuffer m_cmd = VK_NULL_HANDLE;
  VkFence m_fence = VK_NULL_HANDLE;
  VkSemaphore m_acquired = VK_NULL_HANDLE;
  std::vector<VkSemaphore> m_renderDone;  // one per swapchain image
  VkDescriptorPool m_imguiPool = VK_NULL_HANDLE;
  bool m_imguiContext = false, m_imguiGlfw = false, m_imguiVulkan = false;

  ViewerSettings m_settings;
  FlyCamera m_fly;
  FrameHistory m_history;
  uint32_t m_frameIndex = 0;      // frames rendered by this Renderer (FrameInput::frameIndex)
  bool m_haveFrame = false;       // the Renderer's output holds a frame
  scene::Camera m_prevCamera;
  render::Aov m_stagedAov = render::Aov::Color;
  uint32_t m_stagedFrame = ~0u;   // m_frameIndex when the CPU image was staged
  bool m_swapchainStale = false;  // present said out of date or suboptimal
  double m_lastFrameTime = 0.0;
  double m_lastCursorX = 0.0, m_lastCursorY = 0.0;
  bool m_looking = false;
  float m_scroll = 0.0f;
  std::vector<int> m_pendingKeys;
  std::string m_pendingScreenshot;
  uint32_t m_screenshotCount = 0;
};

Viewer::Viewer(const ViewCommandOptions& options) : m_options(options) {
  try {
    init();
  } catch (...) {
    shutdown();
    throw;
  }
}

void Viewer::init() {
  if (!m_options.screenshot.empty() && std::filesystem::path(m_options.screenshot).extension() != ".png") {
    throw Error(fmt::format("--screenshot {}: the file must end in .png", m_options.screenshot), 2);
  }
  // --frames N --screenshot F is the script "frame N", "screenshot F", run before --script.
  if (m_options.frames > 0) {
    ScriptCommand c;
    c.kind = ScriptCommand::Kind::Frame;
    c.frames = m_options.frames;
    m_script.push_back(c);
  }
  if (!m_options.screenshot.empty()) {
    ScriptCommand c;
    c.kind = ScriptCommand::Kind::Screenshot;
    c.name = m_options.screenshot;
    m_script.push_back(c);
  }
  if (!m_options.script.empty()) {
    for (const auto& c : parseScript(m_options.script)) m_script.push_back(c);
  }
  m_settings.frame = m_options.frame;
  m_settings.controls.vsync = !m_options.noVsync;
  m_settings.controls.showPanel = !m_options.noPanel;

  m_glfw = std::make_unique<GlfwSession>();
  m_setup = loadSetup(m_settings.frame.scene);
  m_fly.reset(m_setup.base, glm::length(m_setup.scene.bounds().extent()));
  m_settings.controls.cameraSpeed = m_fly.speed();

  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  const std::string title = "restir: " + m_setup.scene.source;
  m_window = glfwCreateWindow(int(m_settings.frame.renderer.width), int(m_settings.frame.renderer.height), title.c_str(),
                              nullptr, nullptr);
  if (!m_window) throw Error(fmt::format("view: cannot create a window ({})", g_glfwError));
  glfwSetWindowUserPointer(m_window, this);
  // Installed before ImGui's backend, which chains to them.
  glfwSetKeyCallback(m_window, onKey);
  glfwSetScrollCallback(m_window, onScroll);

  vk::ContextOptions ctxOptions = contextOptions(m_options.run);
  uint32_t glfwExtensionCount = 0;
  const char** glfwExtensions = glfwGetRequiredInstanceExtensions(&glfwExtensionCount);
  if (!glfwExtensions) throw Error(fmt::format("view: no Vulkan surface support for this display ({})", g_glfwError));
  ctxOptions.instanceExtensions.assign(glfwExtensions, glfwExtensions + glfwExtensionCount);
  ctxOptions.deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  m_ctx = std::make_unique<vk::Context>(ctxOptions);
  log::info("device: {} ({})", m_ctx->deviceInfo().name, m_ctx->deviceInfo().driver);

  vk::check(glfwCreateWindowSurface(m_ctx->instance(), m_window, nullptr, &m_surface), "glfwCreateWindowSurface");
  VkBool32 canPresent = VK_FALSE;
  vk::check(vkGetPhysicalDeviceSurfaceSupportKHR(m_ctx->physicalDevice(), m_ctx->queueFamily(), m_surface, &canPresent),
            "vkGetPhysicalDeviceSurfaceSupportKHR");
  if (!canPresent) {
    throw Error(fmt::format("view: {}: its graphics+compute queue family {} cannot present to this window (try "
                            "another --device, see `restir devices`)",
                            m_ctx->deviceInfo().name, m_ctx->queueFamily()));
  }

  VkDevice device = m_ctx->device();
  VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = m_ctx->queueFamily();
  vk::check(vkCreateCommandPool(device, &poolInfo, nullptr, &m_pool), "vkCreateCommandPool");
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = m_pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  vk::check(vkAllocateCommandBuffers(device, &alloc, &m_cmd), "vkAllocateCommandBuffers");
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  vk::check(vkCreateFence(device, &fenceInfo, nullptr, &m_fence), "vkCreateFence");
  VkSemaphoreCreateInfo semInfo{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  vk::check(vkCreateSemaphore(device, &semInfo, nullptr, &m_acquired), "vkCreateSemaphore");

  m_swapchain = std::make_unique<Swapchain>(*m_ctx, m_surface);
  m_presenter = std::make_unique<Presenter>(*m_ctx);
  rebuild(/* swapchain = */ true);
  initImGui();
  m_lastFrameTime = glfwGetTime();
}

void Viewer::initImGui() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  m_imguiContext = true;
  ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed (panel_layout.h); write no imgui.ini
  ImGui::StyleColorsDark();
  if (!ImGui_ImplGlfw_InitForVulkan(m_window, /* install_callbacks = */ true)) {
    throw Error("view: Dear ImGui GLFW backend failed to start");
  }
  m_imguiGlfw = true;

  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8}};
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  poolInfo.maxSets = 8;
  poolInfo.poolSizeCount = 1;
  poolInfo.pPoolSizes = sizes;
  vk::check(vkCreateDescriptorPool(m_ctx->device(), &poolInfo, nullptr, &m_imguiPool), "vkCreateDescriptorPool");

  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = m_ctx->instance();
  info.PhysicalDevice = m_ctx->physicalDevice();
  info.Device = m_ctx->device();
  info.QueueFamily = m_ctx->queueFamily();
  info.Queue = m_ctx->queue();
  info.DescriptorPool = m_imguiPool;
  info.MinImageCount = m_swapchain->minImageCount();
  info.ImageCount = std::max(m_swapchain->imageCount(), m_swapchain->minImageCount());
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = checkImGuiVk;
  if (!ImGui_ImplVulkan_Init(&info, m_swapchain->renderPass())) throw Error("view: Dear ImGui Vulkan backend failed to start");
  m_imguiVulkan = true;
  m_ctx->submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

void Viewer::shutdown() {
  if (m_ctx) vkDeviceWaitIdle(m_ctx->device());
  if (m_imguiVulkan) ImGui_ImplVulkan_Shutdown();
  if (m_imguiGlfw) ImGui_ImplGlfw_Shutdown();
  if (m_imguiContext) ImGui::DestroyContext();
  m_imguiVulkan = m_imguiGlfw = m_imguiContext = false;
  if (m_ctx) {
    VkDevice device = m_ctx->device();
    if (m_imguiPool) vkDestroyDescriptorPool(device, m_imguiPool, nullptr);
    for (VkSemaphore s : m_renderDone) vkDestroySemaphore(device, s, nullptr);
    if (m_acquired) vkDestroySemaphore(device, m_acquired, nullptr);
    if (m_fence) vkDestroyFence(device, m_fence, nullptr);
    if (m_pool) vkDestroyCommandPool(device, m_pool, nullptr);
    m_imguiPool = VK_NULL_HANDLE;
    m_renderDone.clear();
    m_acquired = VK_NULL_HANDLE;
    m_fence = VK_NULL_HANDLE;
    m_pool = VK_NULL_HANDLE;
  }
  m_renderer.reset();
  m_presenter.reset();
  m_swapchain.reset();
  if (m_surface) vkDestroySurfaceKHR(m_ctx->instance(), m_surface, nullptr);
  m_surface = VK_NULL_HANDLE;
  m_ctx.reset();
  if (m_window) glfwDestroyWindow(m_window);
  m_window = nullptr;
  m_glfw.reset();
}

void Viewer::rebuild(bool swapchain) {
  vk::check(vkDeviceWaitIdle(m_ctx->device()), "vkDeviceWaitIdle");
  int width = 0, height = 0;
  glfwGetFramebufferSize(m_window, &width, &height);
  const VkExtent2D current = m_swapchain->extent();
  if (swapchain || m_swapchainStale || current.width != uint32_t(width) || current.height != uint32_t(height)) {
    m_swapchain->rebuild(uint32_t(width), uint32_t(height), m_settings.controls.vsync);
    m_swapchainStale = false;
    VkSemaphoreCreateInfo semInfo{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    while (m_renderDone.size() < m_swapchain->imageCount()) {
      VkSemaphore s = VK_NULL_HANDLE;
      vk::check(vkCreateSemaphore(m_ctx->device(), &semInfo, nullptr, &s), "vkCreateSemaphore");
      m_renderDone.push_back(s);
    }
    if (m_imguiVulkan) ImGui_ImplVulkan_SetMinImageCount(m_swapchain->minImageCount());
  }
  const VkExtent2D extent = m_swapchain->extent();
  m_renderer.reset();  // free the old targets before allocating the new ones
  m_settings.frame.renderer.width = extent.width;
  m_settings.frame.renderer.height = extent.height;
  m_renderer = std::make_unique<render::Renderer>(*m_ctx, m_setup.scene, m_settings.frame.renderer);
  m_presenter->resize(extent.width, extent.height);
  m_haveFrame = false;
  m_frameIndex = 0;  // a new Renderer starts its frame sequence (and temporal history) afresh
  m_stagedFrame = ~0u;
}

void Viewer::onKey(GLFWwindow* window, int key, int /* scancode */, int action, int /* mods */) {
  auto* self = static_cast<Viewer*>(glfwGetWindowUserPointer(window));
  if (action != GLFW_PRESS || (self->m_imguiContext && ImGui::GetIO().WantCaptureKeyboard)) return;
  self->m_pendingKeys.push_back(key);
}

void Viewer::onScroll(GLFWwindow* window, double /* dx */, double dy) {
  auto* self = static_cast<Viewer*>(glfwGetWindowUserPointer(window));
  if (self->m_imguiContext && ImGui::GetIO().WantCaptureMouse) return;
  self->m_scroll += float(dy);
}

void Viewer::handleKey(int key) {
  const ViewerSettings before = m_settings;
  PanelActions actions;
  switch (key) {
    case GLFW_KEY_R: actions.resetCamera = true; break;
    case GLFW_KEY_P:
    case GLFW_KEY_F12: actions.screenshot = true; break;
    case GLFW_KEY_V: m_settings.controls.vsync = !m_settings.controls.vsync; break;
    case GLFW_KEY_F1: m_settings.controls.showPanel = !m_settings.controls.showPanel; break;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(m_window, GLFW_TRUE); break;
    default: break;
  }
  applyActions(actions);
  applySettings(before);
}

void Viewer::applyActions(const PanelActions& actions) {
  if (actions.resetCamera) {
    m_fly.setCamera(m_setup.base);
    m_settings.followPath = true;
  }
  if (actions.screenshot && m_pendingScreenshot.empty()) m_pendingScreenshot = nextScreenshotPath();
}

void Viewer::reload() {
  vk::check(vkDeviceWaitIdle(m_ctx->device()), "vkDeviceWaitIdle");
  m_renderer.reset();
  m_setup = loadSetup(m_settings.frame.scene);
  m_fly.reset(m_setup.base, glm::length(m_setup.scene.bounds().extent()));
  m_settings.controls.cameraSpeed = m_fly.speed();
  m_settings.followPath = true;
  glfwSetWindowTitle(m_window, ("restir: " + m_setup.scene.source).c_str());
}

void Viewer::applySettings(const ViewerSettings& before) {
  const render::RendererSettings& now = m_settings.frame.renderer;
  if (m_settings.controls.cameraSpeed != before.controls.cameraSpeed) m_fly.setSpeed(m_settings.controls.cameraSpeed);
  const bool newScene = sceneReloadNeeded(before.frame.scene, m_settings.frame.scene);
  // Only the environment's rotation, intensity or visibility changed: the scene stays, the
  // renderer rewrites its environment and restarts its history; a new Renderer only when the
  // environment's light appears or vanishes (intensity to or from 0).
  bool newRenderer = false;
  if (!newScene && !(m_settings.frame.scene == before.frame.scene)) {
    applyEnvironmentLive(m_settings.frame.scene, m_setup.scene);
    newRenderer = !m_renderer || !m_renderer->updateEnvironment();
    const SceneOptions& o = m_settings.frame.scene;
    log::info("environment: rotation {} degrees, intensity {}, background {} ({})", o.environmentRotation,
              o.environmentIntensity, o.environmentVisible ? "shown" : "hidden",
              newRenderer ? "its light appears or vanishes: new renderer" : "applied live");
    // As after rebuild(): the frame sequence restarts, so the next frames are those a new
    // Renderer with these settings renders (the same images as `restir render`).
    m_haveFrame = false;
    m_frameIndex = 0;
    m_stagedFrame = ~0u;
  }
  if (newScene) reload();
  if (now.width != before.frame.renderer.width || now.height != before.frame.renderer.height) {
    const uint32_t width = now.width, height = now.height;
    m_settings.frame.renderer.width = before.frame.renderer.width;  // the window decides; rebuild() sets them
    m_settings.frame.renderer.height = before.frame.renderer.height;
    resizeWindow(width, height);
  }
  const bool vsync = m_settings.controls.vsync != before.controls.vsync;
  if (vsync) log::info("vsync {}", m_settings.controls.vsync ? "on (FIFO)" : "off");
  if (newScene || vsync || newRenderer) {
    rebuild(vsync);
  } else if (!(now == before.frame.renderer) && m_renderer) {
    m_renderer->applySettings(now);
  }
}

std::string Viewer::nextScreenshotPath() {
  return fmt::format("out/screenshot-{:04}.png", m_screenshotCount++);
}

scene::Camera Viewer::currentCamera() const {
  if (m_setup.path && m_settings.followPath) return m_setup.path->at(m_setup.base, m_settings.controls.pathFrame);
  return m_fly.camera();
}

FlyCamera::Input Viewer::gatherInput(float seconds) {
  FlyCamera::Input in;
  in.seconds = seconds;
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureKeyboard) {
    auto down = [&](int key) { return glfwGetKey(m_window, key) == GLFW_PRESS ? 1.0f : 0.0f; };
    in.forward = down(GLFW_KEY_W) - down(GLFW_KEY_S);
    in.right = down(GLFW_KEY_D) - down(GLFW_KEY_A);
    in.up = down(GLFW_KEY_E) - down(GLFW_KEY_Q);
  }
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(m_window, &x, &y);
  const bool look = glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS &&
                    (m_looking || !io.WantCaptureMouse);
  if (look && m_looking) in.look = glm::vec2(float(x - m_lastCursorX), float(y - m_lastCursorY));
  m_looking = look;
  m_lastCursorX = x;
  m_lastCursorY = y;
  return in;
}

void Viewer::renderOne() {
  const double now = glfwGetTime();
  const float seconds = float(now - m_lastFrameTime);
  m_lastFrameTime = now;

  if (m_scroll != 0.0f) {
    m_fly.scaleSpeed(m_scroll);
    m_settings.controls.cameraSpeed = m_fly.speed();
    m_scroll = 0.0f;
  }
  if (m_setup.path && m_settings.followPath) m_fly.setCamera(currentCamera());
  if (m_fly.update(gatherInput(seconds))) m_settings.followPath = false;

  render::FrameInput input;
  input.camera = currentCamera();
  input.prevCamera = m_haveFrame ? m_prevCamera : input.camera;
  input.frame = m_settings.controls.pathFrame;
  input.frameIndex = m_frameIndex++;
  m_renderer->render(input);
  m_history.add(m_renderer->timings(), seconds * 1000.0f);
  m_renderer->clearTimings();  // the viewer keeps its own bounded history
  m_haveFrame = true;
  m_prevCamera = input.camera;

  if (m_settings.controls.playing) {
    float& time = m_settings.controls.pathFrame;
    time += 1.0f;
    const float length = m_setup.path && !m_setup.path->keyframes().empty() ? m_setup.path->keyframes().back().frame : 0.0f;
    if (m_setup.path && length > 0.0f && time > length) time = 0.0f;
  }
}

PanelInfo Viewer::panelInfo() const {
  PanelInfo info;
  const auto& stats = m_renderer->gpuScene().stats();
  info.scene = m_setup.scene.source;
  info.triangles = stats.triangles;
  info.emissiveTriangles = m_setup.scene.emissiveTriangles.size();
  info.punctualLights = m_setup.scene.punctualLights.size();
  info.device = m_ctx->deviceInfo().name;
  info.driver = m_ctx->deviceInfo().driver;
  info.validation = m_ctx->validationEnabled();
  info.validationErrors = m_ctx->validationErrorCount();
  info.width = m_swapchain->extent().width;
  info.height = m_swapchain->extent().height;
  info.hasPath = m_setup.path.has_value();
  info.pathLength = info.hasPath && !m_setup.path->keyframes().empty() ? m_setup.path->keyframes().back().frame : 0.0f;
  info.camera = currentCamera();
  info.history = &m_history;
  return info;
}

bool Viewer::frame(bool renderNew, const std::string& capture) {
  glfwPollEvents();
  std::vector<int> keys;
  keys.swap(m_pendingKeys);
  for (int key : keys) handleKey(key);

  // Minimised: a 0x0 framebuffer has no swapchain; wait for the window to come back.
  int width = 0, height = 0;
  glfwGetFramebufferSize(m_window, &width, &height);
  while ((width == 0 || height == 0) && !glfwWindowShouldClose(m_window)) {
    glfwWaitEvents();
    glfwGetFramebufferSize(m_window, &width, &height);
  }
  if (glfwWindowShouldClose(m_window)) return false;
  const VkExtent2D extent = m_swapchain->extent();
  if (m_swapchainStale || extent.width != uint32_t(width) || extent.height != uint32_t(height)) rebuild(true);

  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  const ViewerSettings before = m_settings;
  PanelActions actions;
  if (m_settings.controls.showPanel) actions = drawSettingsPanel(m_settings, panelInfo());
  ImGui::Render();
  applyActions(actions);
  try {
    applySettings(before);
  } catch (const Error& e) {  // e.g. a scene file typed into the panel that does not load
    log::warn("{}; keeping the previous settings", e.what());
    m_settings.frame.scene = before.frame.scene;
    reload();
    rebuild(false);
  }

  if (renderNew || !m_haveFrame) renderOne();
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (present(capture)) return true;
    rebuild(true);  // out of date: the frame is lost, render it again at the new size
    renderOne();
  }
  throw Error("view: the swapchain stays out of date");
}

bool Viewer::present(const std::string& capture) {
  VkDevice device = m_ctx->device();
  uint32_t index = 0;
  VkResult acquired = vkAcquireNextImageKHR(device, m_swapchain->handle(), UINT64_MAX, m_acquired, VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) return false;
  if (acquired != VK_SUBOPTIMAL_KHR) vk::check(acquired, "vkAcquireNextImageKHR");

  const render::Aov aov = m_settings.frame.output.aov;
  const bool cpuImage = aov != render::Aov::Color;
  if (cpuImage && (m_stagedAov != aov || m_stagedFrame != m_frameIndex)) {
    m_presenter->stageCpuImage(displayImageOf(aov, m_renderer->readback(aov)));
    m_stagedAov = aov;
    m_stagedFrame = m_frameIndex;
  }
  shared::PresentConstants constants{};
  constants.exposureScale = std::exp2(m_settings.frame.output.exposure);
  constants.aces = isBeauty(aov) ? 1u : 0u;
  constants.srgb = isBeauty(aov) || aov == render::Aov::Albedo ? 1u : 0u;

  const VkExtent2D extent = m_swapchain->extent();
  const VkImage target = m_swapchain->image(index);
  const bool fromWindow = m_swapchain->readable();
  vk::Buffer pixels;
  if (!capture.empty()) {
    if (!fromWindow) log::warn("view: the swapchain cannot be read back; the screenshot omits the panel");
    pixels = vk::Buffer(*m_ctx, VkDeviceSize(extent.width) * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        vk::MemoryUsage::Readback, "screenshot");
  }

  vk::check(vkResetCommandBuffer(m_cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk::check(vkBeginCommandBuffer(m_cmd, &begin), "vkBeginCommandBuffer");
  vk::transitionImage(m_cmd, target, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  m_presenter->record(m_cmd, cpuImage ? nullptr : &m_renderer->outputImage(), constants, target, extent);

  VkRenderPassBeginInfo pass{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  pass.renderPass = m_swapchain->renderPass();
  pass.framebuffer = m_swapchain->framebuffer(index);
  pass.renderArea.extent = extent;
  vkCmdBeginRenderPass(m_cmd, &pass, VK_SUBPASS_CONTENTS_INLINE);
  if (m_settings.controls.showPanel) ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), m_cmd);
  vkCmdEndRenderPass(m_cmd);

  if (!capture.empty()) {
    const VkImage source = fromWindow ? target : m_presenter->encoded().handle();
    const VkImageLayout layout = fromWindow ? VK_IMAGE_LAYOUT_PRESENT_SRC_KHR : VK_IMAGE_LAYOUT_GENERAL;
    vk::transitionImage(m_cmd, source, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent.width, extent.height, 1};
    if (!fromWindow) region.imageExtent = {m_presenter->encoded().width(), m_presenter->encoded().height(), 1};
    vkCmdCopyImageToBuffer(m_cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pixels.handle(), 1, &region);
    vk::transitionImage(m_cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout);
    vk::memoryBarrier(m_cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                      VK_ACCESS_HOST_READ_BIT);
  }
  vk::check(vkEndCommandBuffer(m_cmd), "vkEndCommandBuffer");

  const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_ALL_COMMANDS_BIT;
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &m_acquired;
  submit.pWaitDstStageMask = &waitStage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &m_cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &m_renderDone[index];
  vk::check(vkResetFences(device, 1, &m_fence), "vkResetFences");
  vk::check(vkQueueSubmit(m_ctx->queue(), 1, &submit, m_fence), "vkQueueSubmit");

  VkPresentInfoKHR presentInfo{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  presentInfo.waitSemaphoreCount = 1;
  presentInfo.pWaitSemaphores = &m_renderDone[index];
  presentInfo.swapchainCount = 1;
  VkSwapchainKHR swapchain = m_swapchain->handle();
  presentInfo.pSwapchains = &swapchain;
  presentInfo.pImageIndices = &index;
  const VkResult presented = vkQueuePresentKHR(m_ctx->queue(), &presentInfo);
  vk::check(vkWaitForFences(device, 1, &m_fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR || acquired == VK_SUBOPTIMAL_KHR) {
    m_swapchainStale = true;
  } else {
    vk::check(presented, "vkQueuePresentKHR");
  }

  if (!capture.empty()) {
    const VkExtent2D size = fromWindow ? extent : VkExtent2D{m_presenter->encoded().width(), m_presenter->encoded().height()};
    writeCapture(capture, pixels, size, fromWindow && m_swapchain->bgra());
  }
  return true;
}

void Viewer::writeCapture(const std::string& path, const vk::Buffer& pixels, VkExtent2D extent, bool bgra) {
  // The window as shown: 8-bit values written back unchanged (no tone map, no encoding).
  ImageF shown(extent.width, extent.height);
  const auto* bytes = static_cast<const uint8_t*>(pixels.mapped());
  for (size_t p = 0; p < size_t(extent.width) * extent.height; ++p) {
    const uint8_t* px = bytes + p * 4;
    shown.rgba[p * 4 + 0] = float(px[bgra ? 2 : 0]) / 255.0f;
    shown.rgba[p * 4 + 1] = float(px[1]) / 255.0f;
    shown.rgba[p * 4 + 2] = float(px[bgra ? 0 : 2]) / 255.0f;
    shown.rgba[p * 4 + 3] = 1.0f;
  }
  PngOptions png;
  png.toneMap = ToneMap::None;
  png.srgbEncode = false;
  writePng(path, shown, png);
  const std::string exr = exrPathFor(path);
  writeExr(exr, m_renderer->readback(m_settings.frame.output.aov));
  log::info("wrote {} (window, {}x{}) and {} (linear {})", path, extent.width, extent.height, exr,
            settings::formatChoice(m_settings.frame.output.aov, settings::Choices<render::Aov>(render::kAovChoices)));
}

void Viewer::resizeWindow(uint32_t width, uint32_t height) {
  glfwSetWindowSize(m_window, int(width), int(height));
  const double deadline = glfwGetTime() + 2.0;
  int w = 0, h = 0;
  do {
    glfwWaitEventsTimeout(0.05);
    glfwGetFramebufferSize(m_window, &w, &h);
  } while ((uint32_t(w) != width || uint32_t(h) != height) && glfwGetTime() < deadline);
  if (uint32_t(w) != width || uint32_t(h) != height) log::warn("view: the window is {}x{}, not {}x{}", w, h, width, height);
}

int Viewer::runScript(const std::vector<ScriptCommand>& commands) {
  for (const ScriptCommand& c : commands) {
    switch (c.kind) {
      case ScriptCommand::Kind::Frame:
        for (uint32_t i = 0; i < c.frames; ++i) {
          if (!frame(/* renderNew = */ true)) return 0;
        }
        break;
      case ScriptCommand::Kind::Set: {
        const ViewerSettings before = m_settings;
        setFromText(m_settings, c.name, c.value);
        applySettings(before);
        break;
      }
      case ScriptCommand::Kind::Key: handleKey(scriptKeyCode(c.name)); break;
      case ScriptCommand::Kind::Screenshot:
        if (!frame(/* renderNew = */ false, c.name)) return 0;
        break;
      case ScriptCommand::Kind::Resize: resizeWindow(c.width, c.height); break;
      case ScriptCommand::Kind::Quit: return 0;
    }
    if (!m_pendingScreenshot.empty()) {
      const std::string path = std::exchange(m_pendingScreenshot, {});
      if (!frame(/* renderNew = */ false, path)) return 0;
    }
  }
  return 0;
}

int Viewer::run() {
  if (!m_script.empty()) {
    runScript(m_script);
  } else {
    while (frame(/* renderNew = */ true)) {
      if (!m_pendingScreenshot.empty()) {
        const std::string path = std::exchange(m_pendingScreenshot, {});
        if (!frame(/* renderNew = */ false, path)) break;
      }
    }
  }
  vkDeviceWaitIdle(m_ctx->device());
  checkValidation(*m_ctx);
  return 0;
}

}  // namespace

int runView(const ViewCommandOptions& options) {
  log::setVerbosity(options.run.quiet ? log::Verbosity::Quiet : log::Verbosity::Normal);
  Viewer viewer(options);
  return viewer.run();
}

}  // namespace restir::app
