// Command-line options from the settings declarations (cli.h).
#include "app/cli.h"

#include <fmt/format.h>

#include "app/version.h"

namespace restir::app {
namespace {

constexpr const char* kDescription =
    "restir: a real-time path tracer on Vulkan ray-tracing pipelines (ReSTIR).\n"
    "The beauty image (--aov color) is emission + ReSTIR direct lighting (--direct) + path-traced\n"
    "indirect lighting (--bounces); --mode reference renders an unbiased progressive reference.";

// One option per declaration; groups become CLI11 option groups (help sections).
class CliVisitor {
 public:
  explicit CliVisitor(CLI::App* command) : m_command(command) {}

  template <typename S>
  void group(std::string_view, std::string_view title, S& nested) {
    const std::string outer = m_group;
    m_group = std::string(title);
    nested.visit(*this);
    m_group = outer;
  }
  template <typename T, typename R>
  void operator()(T& field, const settings::Info& info, settings::Range<R> range) {
    add(info, settings::rangeText(range), settings::format(field),
        [&field, range](std::string_view text) { return settings::parse(text, field, range); });
  }
  template <typename E>
  void operator()(E& field, const settings::Info& info, settings::Choices<E> choices) {
    add(info, settings::choicesText(choices), settings::formatChoice(field, choices),
        [&field, choices](std::string_view text) { return settings::parseChoice(text, field, choices); });
  }
  void operator()(std::string& field, const settings::Info& info) {
    add(info, "", field, [&field](std::string_view text) {
      field = std::string(text);
      return std::string();
    });
  }
  // --name alone means on; --name on|off sets it either way.
  void operator()(bool& field, const settings::Info& info) {
    CLI::Option* o = m_command->add_option(
        flag(info),
        [&field, info](const CLI::results_t& r) {
          if (r.empty() || r.back().empty()) {
            field = true;
            return true;
          }
          const std::string error = settings::parseSwitch(r.back(), field);
          if (!error.empty()) throw CLI::ValidationError(flag(info), error);
          return true;
        },
        help(info, "on|off, alone: on; default " + settings::format(field)));
    // No default_str: CLI11 would hand it to the callback when the flag comes without a value.
    o->expected(0, 1)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)->group(groupName());
  }

 private:
  template <typename Parse>
  void add(const settings::Info& info, const std::string& values, const std::string& current, Parse parse) {
    CLI::Option* o = m_command->add_option(
        flag(info),
        [parse, info](const CLI::results_t& r) {
          const std::string error = parse(r.back());
          if (!error.empty()) throw CLI::ValidationError(flag(info), error);
          return true;
        },
        help(info, values));
    o->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)->group(groupName());
    if (!current.empty()) o->default_str(current);
  }
  static std::string flag(const settings::Info& info) { return "--" + std::string(info.name); }
  static std::string help(const settings::Info& info, const std::string& values) {
    std::string h(info.help);
    if (!values.empty() || !info.unit.empty()) {
      h += " [" + values + (values.empty() || info.unit.empty() ? "" : " ") + std::string(info.unit) + "]";
    }
    return h;
  }
  std::string groupName() const { return m_group.empty() ? "Options" : m_group; }

  CLI::App* m_command;
  std::string m_group;
};

}  // namespace

template <typename S>
void addSettingsOptions(CLI::App* command, S& s) {
  CliVisitor v(command);
  s.visit(v);
}
template void addSettingsOptions(CLI::App*, RenderCommandOptions&);
template void addSettingsOptions(CLI::App*, BenchCommandOptions&);
template void addSettingsOptions(CLI::App*, ViewCommandOptions&);

CommandLine::CommandLine(bool viewer) : app(kDescription, "restir") {
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("restir ") + buildCommit(), "Print the commit this binary was built from");
  renderCommand = app.add_subcommand("render", "Render a scene headless to PNG or EXR (the default command)");
  addSettingsOptions(renderCommand, render);
  benchCommand = app.add_subcommand("bench", "Measure per-pass GPU times over many frames (JSON out)");
  addSettingsOptions(benchCommand, bench);
  viewCommand = app.add_subcommand(
      "view", viewer ? "Interactive viewer: a window with a settings panel (needs a display)"
                     : "Interactive viewer (not in this build: use restir)");
  addSettingsOptions(viewCommand, view);
  devicesCommand = app.add_subcommand("devices", "List Vulkan devices and whether each can run restir");
  compareCommand = app.add_subcommand(
      "compare", "Compare two EXR images: relMSE (epsilon 0.01), RMSE, PSNR, what the worst pixels hold");
  compareCommand->add_option("test", compareTest, "Image to measure (.exr)")->required();
  compareCommand->add_option("reference", compareReference, "Reference image (.exr)")->required();
  compareCommand->add_option("--heatmap", compareHeatmap, "Write a per-pixel relative-error heat map (PNG)");
  compareCommand->add_flag("--luminance", compareLuminance,
                           "Compare the images' Rec. 709 luminance instead of RGB (brightness error alone, "
                           "without colour noise)");
  compareCommand->add_option("--json", compareJson,
                             "Write the numbers as JSON (rel_mse, rmse, psnr_db, means, worst_1pct_share, "
                             "pixel_rel_mse_p99, pixel_rel_mse_max, worst_pixel)");
}

}  // namespace restir::app
