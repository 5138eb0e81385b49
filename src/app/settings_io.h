// Settings (core/settings.h) as text: the JSON object the stats and bench files record, the
// `--name value` lines of `restir render --print-settings`, and `set NAME VALUE` by name (viewer
// scripts). Generic over any struct with a visit() member.
#pragma once

#include <string>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/settings.h"

namespace restir::app {

// Nested JSON object: one key per setting (its name), one object per group; enums by name.
class JsonWriter {
 public:
  nlohmann::json json = nlohmann::json::object();
  template <typename S>
  void group(std::string_view key, std::string_view, S& nested) {
    JsonWriter inner;
    nested.visit(inner);
    json[std::string(key)] = inner.json;
  }
  template <typename T, typename R>
  void operator()(T& value, const settings::Info& info, settings::Range<R>) { json[std::string(info.name)] = value; }
  template <typename E>
  void operator()(E& value, const settings::Info& info, settings::Choices<E> c) {
    json[std::string(info.name)] = settings::formatChoice(value, c);
  }
  void operator()(bool& value, const settings::Info& info) { json[std::string(info.name)] = value; }
  void operator()(std::string& value, const settings::Info& info) { json[std::string(info.name)] = value; }
};

template <typename S>
nlohmann::json settingsJson(S s) {  // by value: visit() takes a mutable struct
  JsonWriter w;
  s.visit(w);
  return w.json;
}

// One `--name value` line per setting, strings quoted for a POSIX shell, so that
// `eval restir render $(restir render ... --print-settings)` renders the same frame.
class FlagWriter : public settings::Recurse<FlagWriter> {
 public:
  std::string text;
  template <typename T, typename R>
  void operator()(T& value, const settings::Info& info, settings::Range<R>) { line(info, settings::format(value)); }
  template <typename E>
  void operator()(E& value, const settings::Info& info, settings::Choices<E> c) {
    line(info, settings::formatChoice(value, c));
  }
  void operator()(bool& value, const settings::Info& info) { line(info, settings::format(value)); }
  void operator()(std::string& value, const settings::Info& info) { line(info, shellQuote(value)); }

 private:
  void line(const settings::Info& info, const std::string& value) { text += fmt::format("--{} {}\n", info.name, value); }
  static std::string shellQuote(const std::string& s);
};

template <typename S>
std::string settingsFlags(S s) {
  FlagWriter w;
  s.visit(w);
  return w.text;
}

// Sets the setting called `name` from `value` with the command line's parser; `found` and the
// matched declaration tell the caller what it was. Errors: restir::Error(…, 2) naming the setting.
class NamedSetter : public settings::Recurse<NamedSetter> {
 public:
  NamedSetter(std::string_view name, std::string_view value) : m_name(name), m_value(value) {}
  bool found = false;
  settings::Info info;

  template <typename T, typename R>
  void operator()(T& field, const settings::Info& i, settings::Range<R> r) {
    if (match(i)) check(settings::parse(m_value, field, r));
  }
  template <typename E>
  void operator()(E& field, const settings::Info& i, settings::Choices<E> c) {
    if (match(i)) check(settings::parseChoice(m_value, field, c));
  }
  void operator()(bool& field, const settings::Info& i) {
    if (match(i)) check(settings::parseSwitch(m_value, field));
  }
  void operator()(std::string& field, const settings::Info& i) {
    if (match(i)) field = std::string(m_value);
  }

 private:
  bool match(const settings::Info& i) {
    if (i.name != m_name || found) return false;
    found = true;
    info = i;
    return true;
  }
  void check(const std::string& error) const {
    if (!error.empty()) throw Error(fmt::format("set {}: {}", m_name, error), 2);
  }
  std::string_view m_name, m_value;
};

}  // namespace restir::app
