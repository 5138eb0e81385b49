// Viewer script parsing (see script.h).
#include "app/viewer/script.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include "app/settings_io.h"
#include "app/viewer/settings_panel.h"
#include "core/error.h"

namespace restir::app {

int scriptKeyCode(const std::string& name) {
  struct Key {
    const char* name;
    int code;
  };
  static const Key kKeys[] = {{"R", GLFW_KEY_R},   {"P", GLFW_KEY_P},   {"F12", GLFW_KEY_F12},
                              {"V", GLFW_KEY_V},   {"F1", GLFW_KEY_F1}, {"ESCAPE", GLFW_KEY_ESCAPE}};
  for (const auto& k : kKeys) {
    if (name == k.name) return k.code;
  }
  return -1;
}

std::vector<ScriptCommand> parseScriptText(const std::string& text, const std::string& nameForErrors) {
  std::vector<ScriptCommand> commands;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    auto fail = [&](const std::string& what) { throw Error(fmt::format("{}:{}: {}", nameForErrors, number, what), 2); };
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty() || w[0][0] == '#') continue;
    ScriptCommand c;
    c.line = number;
    const std::string& verb = w[0];
    auto expectArgs = [&](size_t n) {
      if (w.size() != n + 1) fail(fmt::format("'{}' takes {} argument(s)", verb, n));
    };
    auto count = [&](const std::string& word, uint32_t lo, uint32_t hi) {
      const bool digits = std::all_of(word.begin(), word.end(), [](unsigned char ch) { return std::isdigit(ch); });
      const uint32_t v = digits && word.size() <= 7 ? uint32_t(std::stoul(word)) : 0u;
      if (v < lo || v > hi) fail(fmt::format("{}: expected a whole number in [{}, {}], got '{}'", verb, lo, hi, word));
      return v;
    };
    if (verb == "frame") {
      expectArgs(1);
      c.kind = ScriptCommand::Kind::Frame;
      c.frames = count(w[1], 0, 1000000);
    } else if (verb == "resize") {
      expectArgs(2);
      c.kind = ScriptCommand::Kind::Resize;
      c.width = count(w[1], 1, 16384);
      c.height = count(w[2], 1, 16384);
    } else if (verb == "set") {
      expectArgs(2);
      c.kind = ScriptCommand::Kind::Set;
      c.name = w[1];
      c.value = w[2];
      try {
        ViewerSettings scratch;
        setFromText(scratch, c.name, c.value);
      } catch (const Error& e) {
        fail(e.what());
      }
    } else if (verb == "key") {
      expectArgs(1);
      c.kind = ScriptCommand::Kind::Key;
      c.name = w[1];
      std::transform(c.name.begin(), c.name.end(), c.name.begin(), [](unsigned char ch) { return char(std::toupper(ch)); });
      if (scriptKeyCode(c.name) < 0) fail(fmt::format("key: unknown key '{}' (R, P, F12, V, F1, ESCAPE)", w[1]));
    } else if (verb == "screenshot") {
      expectArgs(1);
      c.kind = ScriptCommand::Kind::Screenshot;
      c.name = w[1];
      if (c.name.size() < 4 || c.name.substr(c.name.size() - 4) != ".png") fail("screenshot: the file must end in .png");
    } else if (verb == "quit") {
      expectArgs(0);
      c.kind = ScriptCommand::Kind::Quit;
    } else {
      fail(fmt::format("unknown command '{}' (frame, set, key, screenshot, resize, quit)", verb));
    }
    commands.push_back(c);
  }
  return commands;
}

std::vector<ScriptCommand> parseScript(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw Error(fmt::format("--script {}: cannot open", path), 2);
  std::stringstream text;
  text << file.rdbuf();
  return parseScriptText(text.str(), path);
}

void setFromText(ViewerSettings& settings, const std::string& name, const std::string& value) {
  NamedSetter setter(name, value);
  settings.visit(setter);
  if (!setter.found) {
    throw Error(fmt::format("set: unknown setting '{}' (any command-line setting of `restir view`, e.g. candidates, "
                            "aov, exposure, or a viewer control: vsync, panel, play, time, camera-speed)", name), 2);
  }
}

}  // namespace restir::app
