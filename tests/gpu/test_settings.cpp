// Settings.*: every setting is declared once (core/settings.h visit()) and reaches everything that
// lists settings: each command's CLI options and help, the viewer script's `set`, the stats JSON's
// `settings` and --print-settings; values are parsed and range-checked the same way everywhere.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "app/settings_io.h"
#include "app/viewer/settings_panel.h"
#include "common/environment_test_maps.h"
#include "common/run_command.h"
#include "core/error.h"

namespace restir::test {
namespace {

// Every declaration's info, groups flattened, in visit order.
template <typename S>
std::vector<settings::Info> declarations(S s) {
  std::vector<settings::Info> infos;
  settings::forEachInfo(s, [&](const settings::Info& info) { infos.push_back(info); });
  return infos;
}

// Whether CLI11's help text lists `--name` as an option (followed by '=', a space or a newline).
bool helpLists(const std::string& help, std::string_view name) {
  const std::string flag = "--" + std::string(name);
  for (size_t at = help.find(flag); at != std::string::npos; at = help.find(flag, at + 1)) {
    const char next = at + flag.size() < help.size() ? help[at + flag.size()] : '\n';
    if (next == '=' || next == ' ' || next == '\n') return true;
  }
  return false;
}

// The `--name value` pairs of FlagWriter's text (values unquoted: '' is the empty string).
std::vector<std::pair<std::string, std::string>> flagPairs(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t space = line.find(' ');
    std::string value = line.substr(space + 1);
    if (value.size() >= 2 && value.front() == '\'' && value.back() == '\'') value = value.substr(1, value.size() - 2);
    pairs.emplace_back(line.substr(2, space - 2), value);
  }
  return pairs;
}

// Sets every numeric setting to the low end of its range, flips every switch and picks every
// enum's last choice: a frame unlike the defaults in every field (strings stay).
struct ToExtremes : settings::Recurse<ToExtremes> {
  template <typename T, typename R>
  void operator()(T& v, const settings::Info&, settings::Range<R> r) { v = r.lo; }
  template <typename E>
  void operator()(E& v, const settings::Info&, settings::Choices<E> c) { v = c.back().value; }
  void operator()(bool& v, const settings::Info&) { v = !v; }
  void operator()(std::string&, const settings::Info&) {}
};

// Names of the leaves of a JSON object, nested objects flattened.
void jsonLeaves(const nlohmann::json& j, std::multiset<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_object()) {
      jsonLeaves(*it, out);
    } else {
      out.insert(it.key());
    }
  }
}

TEST(Settings, EveryDeclarationIsAnOptionOfItsCommands) {
  app::CommandLine cli(/*viewer=*/true);
  const std::string render = cli.renderCommand->help(), bench = cli.benchCommand->help(),
                    view = cli.viewCommand->help();
  const auto frame = declarations(app::FrameSettings{});
  // Every group is walked: scene, renderer and its direct/indirect/denoise groups, output.
  std::set<std::string_view> names;
  for (const auto& i : frame) names.insert(i.name);
  for (const char* n : {"scene", "width", "candidates", "bounces", "denoise", "svgf-alpha", "bilateral-radius", "aov"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
  for (const settings::Info& info : frame) {
    EXPECT_TRUE(helpLists(render, info.name)) << "render --help lacks --" << info.name;
    EXPECT_TRUE(helpLists(bench, info.name)) << "bench --help lacks --" << info.name;
    EXPECT_TRUE(helpLists(view, info.name)) << "view --help lacks --" << info.name;
  }
  for (const settings::Info& info : declarations(app::RenderCommandOptions{})) {
    EXPECT_TRUE(helpLists(render, info.name)) << "render --help lacks --" << info.name;
  }
  for (const settings::Info& info : declarations(app::BenchCommandOptions{})) {
    EXPECT_TRUE(helpLists(bench, info.name)) << "bench --help lacks --" << info.name;
  }
  for (const settings::Info& info : declarations(app::ViewCommandOptions{})) {
    EXPECT_TRUE(helpLists(view, info.name)) << "view --help lacks --" << info.name;
  }
}

TEST(Settings, NamesAreUniquePerCommandAndInTheViewer) {
  auto unique = [](const std::vector<settings::Info>& infos, const char* what) {
    std::set<std::string_view> names;
    for (const auto& i : infos) EXPECT_TRUE(names.insert(i.name).second) << what << ": --" << i.name << " twice";
  };
  unique(declarations(app::RenderCommandOptions{}), "render");
  unique(declarations(app::BenchCommandOptions{}), "bench");
  unique(declarations(app::ViewCommandOptions{}), "view");
  unique(declarations(app::ViewerSettings{}), "viewer script");
}

TEST(Settings, ScriptSetReachesEverySettingThroughTheCommandLineParser) {
  app::ViewerSettings viewer;
  const nlohmann::json before = app::settingsJson(viewer);
  const auto pairs = flagPairs(app::settingsFlags(viewer));
  ASSERT_EQ(pairs.size(), declarations(app::ViewerSettings{}).size());
  for (const auto& [name, value] : pairs) {
    EXPECT_NO_THROW(app::setFromText(viewer, name, value)) << "set " << name << " " << value;
  }
  EXPECT_EQ(app::settingsJson(viewer), before);  // each set its own current value back

  // A value changes what it names and nothing else.
  app::setFromText(viewer, "spatial-radius", "12.5");
  EXPECT_EQ(viewer.frame.renderer.direct.spatialRadius, 12.5f);
  app::setFromText(viewer, "denoise", "svgf");
  EXPECT_EQ(viewer.frame.renderer.denoise.mode, passes::DenoiseMode::Svgf);
  app::setFromText(viewer, "vsync", "off");
  EXPECT_FALSE(viewer.controls.vsync);
  EXPECT_THROW(app::setFromText(viewer, "no-such-setting", "1"), Error);
}

TEST(Settings, ScriptAndCommandLineRejectTheSameValues) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"candidates", "0"},       {"candidates", "1025"}, {"clamp", "nan"},         {"history-weight", "inf"},
      {"history-weight", "1.5"}, {"spatial-radius", "-1"}, {"bias", "sometimes"}, {"jitter", "maybe"},
      {"bounces", "3.5"},        {"exposure", "nan"}};
  for (const auto& [name, value] : bad) {
    app::ViewerSettings viewer;
    EXPECT_THROW(app::setFromText(viewer, name, value), Error) << "set " << name << " " << value;
    app::CommandLine cli(true);
    std::vector<std::string> args = {"restir", "render", "--" + name, value};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    EXPECT_THROW(cli.app.parse(int(argv.size()), argv.data()), CLI::ParseError) << "--" << name << " " << value;
  }
}

TEST(Settings, PrintedSettingsParseBackToTheSameFrame) {
  app::FrameSettings changed;
  ToExtremes extremes;
  changed.visit(extremes);
  changed.scene.cameraPath = "orbit";
  const std::string printed = app::settingsFlags(changed);
  app::CommandLine cli(true);
  std::vector<std::string> args = {"restir", "render"};
  for (const auto& [name, value] : flagPairs(printed)) {
    args.push_back("--" + name);
    args.push_back(value);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  cli.app.parse(int(argv.size()), argv.data());
  EXPECT_EQ(app::settingsJson(cli.render.frame), app::settingsJson(changed));
  EXPECT_NE(app::settingsJson(cli.render.frame), app::settingsJson(app::FrameSettings{}));
}

TEST(Settings, StatsJsonRecordsEverySettingOfTheFrame) {
  const auto dir = std::filesystem::temp_directory_path() / ("restir_settings_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string stats = (dir / "stats.json").string();
  const RunResult r = runCommand(std::string(RESTIR_BINARY) + " render --width 8 --height 8 --direct preview "
                                 "--candidates 7 --quiet --out " + (dir / "x.exr").string() + " --stats " + stats);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["meta"].contains("settings"));
  const nlohmann::json& s = j["meta"]["settings"];
  EXPECT_EQ(s["renderer"]["direct"]["candidates"], 7);
  std::multiset<std::string> leaves;
  jsonLeaves(s, leaves);
  const auto frame = declarations(app::FrameSettings{});
  EXPECT_EQ(leaves.size(), frame.size());
  for (const settings::Info& info : frame) {
    EXPECT_EQ(leaves.count(std::string(info.name)), 1u) << "settings JSON lacks " << info.name;
  }
  std::filesystem::remove_all(dir);
}

// meta.environment_radiance is the environment's mean radiance over the sphere, for a map too
// (intensity x its solid-angle-weighted mean): a constant map of 2 at intensity 1.5 gives 3.
TEST(Settings, StatsJsonGivesTheEnvironmentsMeanRadiance) {
  const auto dir = std::filesystem::temp_directory_path() / ("restir_envstats_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string map = (dir / "two.exr").string();
  writeExrFile(map, 16, 8, std::vector<glm::vec3>(16 * 8, glm::vec3(2.0f)));
  const auto radiance = [&](const std::string& environment) {
    const std::string stats = (dir / "stats.json").string();
    const RunResult r = runCommand(std::string(RESTIR_BINARY) + " render --width 8 --height 8 --quiet --environment " +
                                   environment + " --out " + (dir / "x.exr").string() + " --stats " + stats);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    std::ifstream in(stats);
    return nlohmann::json::parse(in)["meta"]["environment_radiance"].get<std::vector<double>>();
  };
  for (double c : radiance(map + " --environment-intensity 1.5")) EXPECT_NEAR(c, 3.0, 1e-5);
  const std::vector<double> constant = radiance("0.5,0.25,1");
  ASSERT_EQ(constant.size(), 3u);
  EXPECT_DOUBLE_EQ(constant[0], 0.5);
  EXPECT_DOUBLE_EQ(constant[1], 0.25);
  EXPECT_DOUBLE_EQ(constant[2], 1.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace restir::test
