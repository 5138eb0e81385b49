// `restir render`: load, render N frames headless, write the last one (and optional stats).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/settings_io.h"
#include "app/scene_setup.h"
#include "app/version.h"
#include "core/error.h"
#include "core/image.h"
#include "core/log.h"
#include "core/metrics.h"
#include "core/progress.h"
#include "core/safe_file.h"
#include "core/stats.h"
#include "frame/renderer.h"
#include "scene/loader.h"
#include "vk/context.h"

namespace restir::app {

namespace {

// Frame f of the run. With --freeze-frame N every frame shows frame N (its camera; the scene
// was frozen there by freezeAnimation), a still view whose random streams still advance with f.
void renderFrame(render::Renderer& renderer, const Setup& setup, uint32_t f, int freezeFrame = -1) {
  render::FrameInput input;
  input.frameIndex = f;
  if (freezeFrame >= 0) {
    input.frame = float(freezeFrame);
    input.camera = setup.cameraAt(input.frame);
    input.prevCamera = input.camera;
  } else {
    input.frame = float(f);
    input.camera = setup.cameraAt(float(f));
    input.prevCamera = f > 0 ? setup.cameraAt(float(f) - 1.0f) : input.camera;
  }
  renderer.render(input);
}

// --freeze-frame N: every animated instance is held where it is at frame N (its transform at N
// becomes its fixed transform, its motion is removed), so the scene has no motion and
// --accumulate takes the running mean of a still view of frame N. Emitters are collected again
// at their frozen place.
void freezeAnimation(scene::Scene& scene, float frame) {
  bool changed = false;
  for (scene::Instance& instance : scene.instances) {
    if (instance.motion.type == scene::InstanceMotion::Type::None) continue;
    instance.worldFromObject = scene::instanceTransformAt(instance, frame);
    instance.motion = scene::InstanceMotion{};
    changed = true;
  }
  if (changed) scene::collectEmissiveTriangles(scene);
}

// GPU memory by category now and at its peak (vk/memory.h), and the frame resources: everything
// but the scene's geometry and acceleration structures.
nlohmann::json memoryJson(const vk::MemoryTracker& m) {
  nlohmann::json current = nlohmann::json::object(), peak = nlohmann::json::object();
  for (size_t c = 0; c < size_t(vk::MemoryCategory::Count); ++c) {
    current[vk::memoryCategoryName(vk::MemoryCategory(c))] = m.current[c];
    peak[vk::memoryCategoryName(vk::MemoryCategory(c))] = m.peak[c];
  }
  const uint64_t scene = m.current[size_t(vk::MemoryCategory::SceneGeometry)] +
                         m.current[size_t(vk::MemoryCategory::AccelerationStructures)];
  return {{"bytes", current}, {"peak_bytes", peak}, {"total_bytes", m.total}, {"peak_total_bytes", m.peakTotal},
          {"frame_resources_bytes", m.total - scene}};
}

// Facts of the run (scene statistics, device) and `settings`, every value the frame was made with.
// The environment's average radiance over the sphere (W sr^-1 m^-2 per channel): the constant
// itself, or intensity x the map's solid-angle-weighted mean; zero without an environment.
nlohmann::json environmentRadianceJson(const scene::Scene& s) {
  glm::vec3 l = s.environment;
  if (s.environmentMap) l = s.environmentMap->intensity() * s.environmentMap->averageRadiance();
  return {l.x, l.y, l.z};
}

nlohmann::json statsMeta(const FrameSettings& frame, uint32_t frames, const Setup& setup, const vk::Context& ctx,
                         const render::Renderer& renderer) {
  const auto& st = renderer.gpuScene().stats();
  return {
      {"scene", setup.scene.source},
      {"commit", buildCommit()},
      {"width", frame.renderer.width},
      {"height", frame.renderer.height},
      {"frames", frames},
      {"device", ctx.deviceInfo().name},
      {"driver", ctx.deviceInfo().driver},
      {"triangles", st.triangles},
      {"instanced_triangles", st.instancedTriangles},
      {"emissive_triangles", setup.scene.emissiveTriangles.size()},
      {"punctual_lights", setup.scene.punctualLights.size()},
      {"blas_build_ms", st.blasBuildMs},
      {"blas_compact_ms", st.blasCompactMs},
      {"blas_bytes", st.blasBytes},
      {"blas_bytes_uncompacted", st.blasBytesUncompacted},
      {"geometry_bytes", st.geometryBytes},
      {"scene_load_s", setup.loadSeconds},
      {"environment_radiance", environmentRadianceJson(setup.scene)},
      {"reference_samples", renderer.referenceSamples()},
      {"reference_batch", renderer.referenceBatchSize()},
      {"settings", settingsJson(frame)},
      {"memory", memoryJson(ctx.memory())},
  };
}

// Reference mode: --spp samples per pixel in batches of referenceBatchSize() (one submit each),
// with a progress bar on a terminal. The image is that of frame --frames - 1, the frame realtime
// mode writes (or of --freeze-frame): its camera on the --camera-path and its animation time
// (instance motion), so a reference for frame N of a moving run is `--mode reference --frames N+1`.
void renderReferenceSamples(render::Renderer& renderer, const Setup& setup, const RenderCommandOptions& options) {
  render::FrameInput input;
  input.frame = float(options.freezeFrame >= 0 ? uint32_t(options.freezeFrame) : options.frames - 1);
  input.camera = setup.cameraAt(input.frame);
  input.prevCamera = input.camera;
  std::optional<ProgressBar> progress;
  if (!options.run.quiet) progress.emplace("reference", options.spp);
  const auto start = std::chrono::steady_clock::now();
  uint32_t done = 0;
  while (done < options.spp) {
    const uint32_t n = std::min(renderer.referenceBatchSize(), options.spp - done);
    input.frameIndex = done;
    renderer.renderReference(input, n);
    done += n;
    if (progress) progress->update(done);
  }
  if (progress) progress->finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log::info("reference: {} samples per pixel in {:.2f} s ({:.1f} samples per pixel per second)", done, seconds,
            seconds > 0.0 ? done / seconds : 0.0);
}

// bench --trace-limits: after the measured frames, each kind of bare trace (--trace-only) over the
// same scene and camera, `frames` frames each after a short warm-up: its median time, the rays
// it traced (pixels with output x > 0) and the rays per second.
nlohmann::json traceLimits(render::Renderer& renderer, const Setup& setup, const BenchCommandOptions& options) {
  nlohmann::json limits = nlohmann::json::object();
  render::RendererSettings rs = options.frame.renderer;
  for (const auto& [name, mode] : {std::pair{"primary", passes::TraceOnly::Primary},
                                   std::pair{"shadow", passes::TraceOnly::Shadow},
                                   std::pair{"random", passes::TraceOnly::Random}}) {
    rs.traceOnly = mode;
    renderer.applySettings(rs);
    for (uint32_t f = 0; f < 5; ++f) renderFrame(renderer, setup, options.warmup + options.frames + f);
    renderer.clearTimings();
    for (uint32_t f = 0; f < options.frames; ++f) renderFrame(renderer, setup, options.warmup + options.frames + 5 + f);
    // One more frame with the ray counters on: they must agree with the output image.
    renderer.takeRayCounts();
    renderer.setRayCounting(true);
    renderFrame(renderer, setup, options.warmup + 2 * options.frames + 5);
    renderer.setRayCounting(false);
    const auto counted = renderer.takeRayCounts();
    double ms = 0.0;
    for (const auto& t : renderer.timings()) {
      if (t.name == std::string("trace-") + name) ms = median(t.milliseconds);
    }
    const ImageF traced = renderer.readbackImage(renderer.traceOnlyImage());
    double rays = 0.0;
    for (size_t p = 0; p < size_t(traced.width) * traced.height; ++p) rays += traced.rgba[p * 4] > 0.0f ? 1.0 : 0.0;
    const double raysCounted = counted.count("trace-only") ? double(counted.at("trace-only")) : 0.0;
    limits[name] = {{"rays", rays}, {"rays_counted", raysCounted}, {"median_ms", ms},
                    {"grays_per_s", ms > 0.0 ? rays / (ms * 1e6) : 0.0}};
  }
  rs.traceOnly = passes::TraceOnly::Off;
  renderer.applySettings(rs);
  renderer.clearTimings();
  return limits;
}

// Rays per frame of each tracing pass (shared/ray_counters.h), counted over a few frames after
// the measured ones: counting costs an atomic per ray, so it never runs in a timed frame.
nlohmann::json raysPerFrame(render::Renderer& renderer, const Setup& setup, const BenchCommandOptions& options) {
  constexpr uint32_t kCountedFrames = 4;
  renderer.takeRayCounts();
  renderer.setRayCounting(true);
  const uint32_t first = options.warmup + options.frames;
  for (uint32_t f = 0; f < kCountedFrames; ++f) renderFrame(renderer, setup, first + f);
  renderer.setRayCounting(false);
  nlohmann::json rays = nlohmann::json::object();
  for (const auto& [scope, count] : renderer.takeRayCounts()) rays[scope] = double(count) / kCountedFrames;
  return rays;
}

// Each tracing pass's rays per second (its rays per frame over its median time) as a fraction
// of the bare trace of the same kind of ray on the same scene and camera (meta.trace_limits):
// primary rays for the G-buffer, shadow rays for the passes that test visibility, random
// (incoherent bounce) rays for the path tracers.
nlohmann::json rayThroughput(const nlohmann::json& rays, const nlohmann::json& limits,
                             const std::vector<PassTiming>& timings) {
  nlohmann::json out = nlohmann::json::object();
  for (const PassTiming& t : timings) {
    if (!rays.contains(t.name) || t.milliseconds.empty()) continue;
    const bool primary = t.name == "gbuffer";
    const bool paths = t.name == "indirect" || t.name == "gi-initial" || t.name == "reference";
    const char* kind = primary ? "primary" : paths ? "random" : "shadow";
    const double ms = median(t.milliseconds), perFrame = rays[t.name].get<double>();
    const double grays = ms > 0.0 ? perFrame / (ms * 1e6) : 0.0;
    nlohmann::json entry = {{"rays_per_frame", perFrame}, {"median_ms", ms}, {"grays_per_s", grays}, {"bare", kind}};
    if (limits.contains(kind) && limits[kind]["grays_per_s"].get<double>() > 0.0) {
      entry["fraction_of_bare"] = grays / limits[kind]["grays_per_s"].get<double>();
    }
    out[t.name] = entry;
  }
  return out;
}

}  // namespace

int runRender(const RenderCommandOptions& options) {
  log::setVerbosity(options.run.quiet ? log::Verbosity::Quiet : log::Verbosity::Normal);
  const render::Aov aov = options.frame.output.aov;
  const std::string ext = std::filesystem::path(options.out).extension().string();
  if (ext != ".png" && ext != ".exr") {
    throw Error(fmt::format("--out {}: the file must end in .png or .exr", options.out), 2);
  }
  // Unwritable outputs fail now, not after the frames are rendered.
  checkWritable(options.out);
  if (!options.stats.empty()) checkWritable(options.stats);
  Setup setup = loadSetup(options.frame.scene);
  if (options.freezeFrame >= 0) freezeAnimation(setup.scene, float(options.freezeFrame));
  vk::Context ctx(contextOptions(options.run));
  log::info("device: {} ({})", ctx.deviceInfo().name, ctx.deviceInfo().driver);
  // Only the AOV this run writes gets its AOV-only image (render::AovImages).
  render::Renderer renderer(ctx, setup.scene, options.frame.renderer, render::aovImagesFor(aov));
  const auto& sceneStats = renderer.gpuScene().stats();
  log::info("scene {}: {} triangles ({} instanced), {} emissive triangles, {} punctual lights; BLAS build {:.2f} ms",
            setup.scene.source, sceneStats.triangles, sceneStats.instancedTriangles,
            setup.scene.emissiveTriangles.size(), setup.scene.punctualLights.size(), sceneStats.blasBuildMs);

  if (options.frame.renderer.mode == render::RenderMode::Reference) {
    renderReferenceSamples(renderer, setup, options);
  } else {
    for (uint32_t f = 0; f < options.frames; ++f) renderFrame(renderer, setup, f, options.freezeFrame);
  }

  ImageF raw = renderer.readback(aov);
  if (ext == ".exr") {
    writeExr(options.out, raw);
  } else {
    PngOptions png;
    png.exposure = options.frame.output.exposure;
    const bool beauty = render::isRadianceAov(aov);
    png.toneMap = beauty ? ToneMap::Aces : ToneMap::None;
    png.srgbEncode = beauty || aov == render::Aov::Albedo;
    writePng(options.out, beauty || aov == render::Aov::Albedo ? raw : render::displayAov(aov, raw), png);
  }
  log::info("wrote {} ({}x{}, {} frame(s))", options.out, options.frame.renderer.width, options.frame.renderer.height,
            options.frames);
  if (!options.stats.empty()) {
    writeStatsJson(options.stats, statsMeta(options.frame, options.frames, setup, ctx, renderer), renderer.timings());
  }
  checkValidation(ctx);
  return 0;
}

int runBench(const BenchCommandOptions& options) {
  log::setVerbosity(options.run.quiet ? log::Verbosity::Quiet : log::Verbosity::Normal);
  const render::RendererSettings& rs = options.frame.renderer;
  checkWritable(options.json);
  Setup setup = loadSetup(options.frame.scene);
  vk::Context ctx(contextOptions(options.run));
  // bench reads back no AOV: none of the AOV-only images (render::AovImages) is allocated.
  render::Renderer renderer(ctx, setup.scene, rs, render::AovImages::none());
  for (uint32_t f = 0; f < options.warmup; ++f) renderFrame(renderer, setup, f);
  renderer.clearTimings();
  for (uint32_t f = 0; f < options.frames; ++f) renderFrame(renderer, setup, options.warmup + f);
  nlohmann::json meta = statsMeta(options.frame, options.frames, setup, ctx, renderer);
  meta["warmup_frames"] = options.warmup;
  const std::vector<PassTiming> timings = renderer.timings();
  meta["rays_per_frame"] = raysPerFrame(renderer, setup, options);
  if (options.traceLimits) {
    meta["trace_limits"] = traceLimits(renderer, setup, options);
    meta["ray_throughput"] = rayThroughput(meta["rays_per_frame"], meta["trace_limits"], timings);
  }
  writeStatsJson(options.json, meta, timings);
  if (options.run.quiet) {
    checkValidation(ctx);
    return 0;
  }
  std::printf("%s %ux%u on %s: %llu triangles, BLAS build %.3f ms\n", setup.scene.source.c_str(), rs.width,
              rs.height, ctx.deviceInfo().name.c_str(),
              static_cast<unsigned long long>(renderer.gpuScene().stats().triangles),
              renderer.gpuScene().stats().blasBuildMs);
  for (const auto& p : timings) {
    std::printf("  %-12s median %8.4f ms  p90 %8.4f ms  (%zu frames)\n", p.name.c_str(), median(p.milliseconds),
                percentile(p.milliseconds, 90.0), p.milliseconds.size());
  }
  for (const auto& [scope, rays] : meta["rays_per_frame"].items()) {
    std::printf("  %-12s %12.0f rays per frame\n", scope.c_str(), rays.get<double>());
  }
  if (options.traceLimits) {
    for (const auto& [pass, r] : meta["ray_throughput"].items()) {
      std::printf("  %-12s %10.2f Mrays/s = %5.1f %% of bare %s\n", pass.c_str(), r["grays_per_s"].get<double>() * 1e3,
                  r.contains("fraction_of_bare") ? r["fraction_of_bare"].get<double>() * 100.0 : 0.0,
                  r["bare"].get<std::string>().c_str());
    }
    for (const auto& [kind, limit] : meta["trace_limits"].items()) {
      std::printf("  bare %-7s %10.0f rays  median %8.4f ms  %10.2f Mrays/s\n", kind.c_str(), limit["rays"].get<double>(),
                  limit["median_ms"].get<double>(), limit["grays_per_s"].get<double>() * 1e3);
    }
  }
  checkValidation(ctx);
  return 0;
}

int runDevices() {
  auto devices = vk::listDevices();
  if (devices.empty()) {
    std::printf("no Vulkan devices\n");
    return 1;
  }
  bool any = false;
  for (const auto& d : devices) {
    std::printf("%u: %s [%s, Vulkan %s, %s]: %s\n", d.index, d.name.c_str(), d.type.c_str(), d.apiVersion.c_str(),
                d.driver.c_str(), d.usable ? "can run restir" : ("cannot run restir (missing " + d.missing + ")").c_str());
    any = any || d.usable;
  }
  return any ? 0 : 1;
}

int runCompare(const std::string& test, const std::string& reference, const std::string& heatmap,
               const std::string& json, bool luminance) {
  if (!heatmap.empty()) checkWritable(heatmap);
  if (!json.empty()) checkWritable(json);
  ImageF a = readExr(test);
  ImageF b = readExr(reference);
  // NaN or infinite pixels make every metric meaningless (a NaN reference gave PSNR inf).
  requireFinite(a, test);
  requireFinite(b, reference);
  if (a.width != b.width || a.height != b.height) {
    throw Error(fmt::format("{}: size {}x{} differs from {} ({}x{})", test, a.width, a.height, reference, b.width,
                            b.height));
  }
  if (luminance) {
    a = luminanceImage(a);
    b = luminanceImage(b);
  }
  const ImageError e = compareImages(a, b);
  std::printf("relMSE: %.6g\nRMSE: %.6g\nPSNR: %.4f\nmean: %.6g %.6g\n", e.relMse, e.rmse, e.psnr, e.meanA, e.meanB);
  std::printf("worst 1%% share: %.4f\npixel relMSE p99: %.6g\npixel relMSE max: %.6g at (%u, %u), test %.6g, reference %.6g\n",
              e.worstPercentShare, e.pixelRelMseP99, e.pixelRelMseMax, e.worstX, e.worstY, e.worstTest,
              e.worstReference);
  if (!heatmap.empty()) {
    PngOptions png;
    png.toneMap = ToneMap::None;
    png.srgbEncode = false;
    writePng(heatmap, errorHeatmap(a, b), png);
  }
  if (!json.empty()) {
    // Non-finite numbers (PSNR of identical images, NaN pixels) are written as null.
    const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    const nlohmann::json out = {
        {"test", test},
        {"reference", reference},
        {"width", a.width},
        {"height", a.height},
        {"epsilon", kRelMseEpsilon},
        {"channels", luminance ? "luminance" : "rgb"},
        {"rel_mse", number(e.relMse)},
        {"rmse", number(e.rmse)},
        {"psnr_db", number(e.psnr)},
        {"mean_test", number(e.meanA)},
        {"mean_reference", number(e.meanB)},
        {"mean_ratio", number(e.meanB != 0.0 ? e.meanA / e.meanB : std::nan(""))},
        {"worst_1pct_share", number(e.worstPercentShare)},
        {"pixel_rel_mse_p99", number(e.pixelRelMseP99)},
        {"pixel_rel_mse_max", number(e.pixelRelMseMax)},
        {"worst_pixel",
         {{"x", e.worstX}, {"y", e.worstY}, {"test", number(e.worstTest)}, {"reference", number(e.worstReference)}}},
    };
    const std::string text = out.dump(2) + "\n";
    writeFileAtomic(json, text.data(), text.size());
  }
  return 0;
}

}  // namespace restir::app
