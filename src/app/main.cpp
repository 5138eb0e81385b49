// restir: command line. `restir render` (the default), `restir bench`, `restir view`, `restir devices`, `restir compare`.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/viewer/view_options.h"
#include "core/error.h"
#include "render/renderer.h"

namespace {

constexpr const char* kDescription =
    "restir: a real-time path tracer on Vulkan ray-tracing pipelines (ReSTIR).\n"
    "The beauty image (--aov color) is emission + ReSTIR direct lighting (--direct) + path-traced\n"
    "indirect lighting (--bounces); --mode reference renders an unbiased progressive reference.";

}  // namespace

// restir-headless is built without the viewer (no GLFW/X11 at run time).
#ifndef RESTIR_HAVE_VIEWER
#define RESTIR_HAVE_VIEWER 0
#endif

int main(int argc, char** argv) {
  using namespace restir;
  CLI::App cli(kDescription, "restir");
  cli.require_subcommand(0, 1);

  app::RenderOptions render;
  std::string aovList;
  for (const auto& n : render::aovNames()) aovList += (aovList.empty() ? "" : "|") + n;
  CLI::App* renderCmd = cli.add_subcommand("render", "Render a scene headless to PNG or EXR (the default command)");
  renderCmd->add_option("--scene", render.scene, "builtin:default|builtin:many-lights|builtin:plane or a .gltf/.glb file")
      ->capture_default_str();
  renderCmd->add_option("--width", render.width, "Image width in pixels")->capture_default_str()->check(CLI::Range(1u, 16384u));
  renderCmd->add_option("--height", render.height, "Image height in pixels")->capture_default_str()->check(CLI::Range(1u, 16384u));
  renderCmd->add_option("--frames", render.frames, "Frames to render; the last one is written")
      ->capture_default_str()->check(CLI::Range(1u, 1000000u));
  renderCmd->add_option("--out", render.out, "Output file: .png (tone-mapped sRGB) or .exr (linear float)")
      ->capture_default_str();
  renderCmd->add_option("--aov", render.aov, "Buffer to write: " + aovList)->capture_default_str();
  renderCmd->add_option("--exposure", render.exposure, "Exposure in stops for PNG output")->capture_default_str();
  renderCmd->add_option("--stats", render.stats, "Write per-pass GPU times (JSON) to this file");
  renderCmd->add_option("--camera", render.camera, "glTF camera index (default: the first camera, else one framing the scene)");
  renderCmd->add_option("--camera-path", render.cameraPath, "Camera motion: a JSON keyframe file, or 'orbit'");
  renderCmd->add_option("--device", render.device, "Vulkan device: index or name substring (see `restir devices`)");
  renderCmd->add_flag("--validate", render.validate, "Enable the Khronos validation layer; validation errors fail the run");
  renderCmd->add_option("--lights", render.lights, "builtin:many-lights: number of emissive triangles");
  renderCmd->add_option("--freeze-frame", render.freezeFrame,
                        "Render every frame as frame N: its --camera-path camera and animation time, a still view "
                        "(with --accumulate: a converged reference of frame N of a moving run)")
      ->check(CLI::Range(0, 1000000));
  renderCmd->add_flag("--jitter", render.jitter, "Jitter primary rays within each pixel (R2 sequence)");
  renderCmd->add_flag("--quiet", render.quiet, "Print errors only");
  app::addLightingOptions(renderCmd, render);
  app::addIndirectOptions(renderCmd, render, /*spp=*/true);
  app::addDenoiseOptions(renderCmd, render);

  app::BenchOptions bench;
  bench.render.frames = 100;
  bench.render.width = 1920;
  bench.render.height = 1080;
  CLI::App* benchCmd = cli.add_subcommand("bench", "Measure per-pass GPU times over many frames (JSON out)");
  benchCmd->add_option("--scene", bench.render.scene, "Scene, as for render")->capture_default_str();
  benchCmd->add_option("--width", bench.render.width, "Image width")->capture_default_str()->check(CLI::Range(1u, 16384u));
  benchCmd->add_option("--height", bench.render.height, "Image height")->capture_default_str()->check(CLI::Range(1u, 16384u));
  benchCmd->add_option("--frames", bench.render.frames, "Measured frames")->capture_default_str()->check(CLI::Range(1u, 1000000u));
  benchCmd->add_option("--warmup", bench.warmup, "Unmeasured frames first")->capture_default_str()->check(CLI::Range(0u, 100000u));
  benchCmd->add_option("--json", bench.json, "Statistics file (JSON)")->capture_default_str();
  benchCmd->add_option("--lights", bench.render.lights, "builtin:many-lights: number of emissive triangles");
  benchCmd->add_option("--camera", bench.render.camera, "glTF camera index");
  benchCmd->add_option("--camera-path", bench.render.cameraPath, "Camera motion: a JSON keyframe file, or 'orbit'");
  benchCmd->add_option("--device", bench.render.device, "Vulkan device: index or name substring");
  benchCmd->add_flag("--validate", bench.render.validate, "Enable the Khronos validation layer");
  benchCmd->add_flag("--jitter", bench.render.jitter, "Jitter primary rays");
  benchCmd->add_flag("--quiet", bench.render.quiet, "Print errors only");
  app::addLightingOptions(benchCmd, bench.render);
  app::addIndirectOptions(benchCmd, bench.render);
  app::addDenoiseOptions(benchCmd, bench.render);

  app::ViewOptions view;
  CLI::App* viewCmd = cli.add_subcommand(
      "view", RESTIR_HAVE_VIEWER ? "Interactive viewer: a window with a settings panel (needs a display)"
                                 : "Interactive viewer (not in this build: use restir)");
  viewCmd->add_option("--scene", view.render.scene, "Scene, as for render")->capture_default_str();
  viewCmd->add_option("--width", view.render.width, "Window width")->capture_default_str()->check(CLI::Range(1u, 16384u));
  viewCmd->add_option("--height", view.render.height, "Window height")->capture_default_str()->check(CLI::Range(1u, 16384u));
  viewCmd->add_option("--camera", view.render.camera, "glTF camera index");
  viewCmd->add_option("--camera-path", view.render.cameraPath, "Camera motion: a JSON keyframe file, or 'orbit'");
  viewCmd->add_option("--device", view.render.device, "Vulkan device: index or name substring");
  viewCmd->add_flag("--validate", view.render.validate, "Enable the Khronos validation layer; errors fail the run");
  viewCmd->add_option("--lights", view.render.lights, "builtin:many-lights: number of emissive triangles");
  viewCmd->add_flag("--jitter", view.render.jitter, "Jitter primary rays");
  viewCmd->add_option("--aov", view.render.aov, "Buffer to show: " + aovList)->capture_default_str();
  viewCmd->add_option("--exposure", view.render.exposure, "Exposure in stops")->capture_default_str();
  viewCmd->add_flag("--quiet", view.render.quiet, "Print errors only");
  viewCmd->add_option("--frames", view.frames, "Scripted: render N frames, then exit")->check(CLI::Range(1u, 1000000u));
  viewCmd->add_option("--screenshot", view.screenshot,
                      "Scripted: then write the window to this .png and the linear output to the .exr beside it");
  viewCmd->add_option("--script", view.script, "Run viewer commands from this file (frame, set, key, screenshot, quit)");
  viewCmd->add_flag("--no-panel", view.noPanel, "Hide the settings panel (F1 toggles it)");
  viewCmd->add_flag("!--no-vsync", view.vsync, "Present without waiting for vertical sync (MAILBOX or IMMEDIATE)");
  app::addLightingOptions(viewCmd, view.render);
  app::addIndirectOptions(viewCmd, view.render);
  app::addDenoiseOptions(viewCmd, view.render);

  cli.add_subcommand("devices", "List Vulkan devices and whether each can run restir");

  std::string compareA, compareB, heatmap, compareJson;
  CLI::App* compareCmd = cli.add_subcommand("compare", "Compare two EXR images: relMSE (epsilon 0.01), RMSE, PSNR, what the worst pixels hold");
  compareCmd->add_option("test", compareA, "Image to measure (.exr)")->required();
  compareCmd->add_option("reference", compareB, "Reference image (.exr)")->required();
  compareCmd->add_option("--heatmap", heatmap, "Write a per-pixel relative-error heat map (PNG)");
  compareCmd->add_option("--json", compareJson,
                         "Write the numbers as JSON (rel_mse, rmse, psnr_db, means, worst_1pct_share, "
                         "pixel_rel_mse_p99, pixel_rel_mse_max, worst_pixel)");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "restir: %s (see --help)\n", e.what());
    return 2;
  }

  try {
    if (cli.got_subcommand("view")) {
#if RESTIR_HAVE_VIEWER
      return app::runView(view);
#else
      std::fprintf(stderr, "restir: this build has no viewer (use restir)\n");
      return 2;
#endif
    }
    if (cli.got_subcommand("devices")) return app::runDevices();
    if (cli.got_subcommand("bench")) return app::runBench(bench);
    if (cli.got_subcommand("compare")) return app::runCompare(compareA, compareB, heatmap, compareJson);
    return app::runRender(render);
  } catch (const Error& e) {
    std::fprintf(stderr, "restir: %s\n", e.what());
    return e.exitCode();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "restir: out of host memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "restir: internal error: %s\n", e.what());
    return 1;
  }
}
