// Settings declared once. Every settings struct lists each of its fields in one member,
//
//   template <typename V> void visit(V& v) {
//     v(candidates, {"candidates", "Initial RIS candidates per pixel (M)"}, settings::Range<uint32_t>{1, 1024});
//     v(lambertOnly, {"lambert", "Diffuse lobe only"});
//     v(mode, {"direct", "Direct lighting"}, kDirectModeChoices);
//     v.group("indirect", "Indirect lighting", indirect);   // a nested struct with its own visit
//   }
//
// and visitors turn the declarations into everything that lists settings: command-line options
// (app/cli.cpp), the viewer's widgets and its script `set` (app/viewer/settings_panel.cpp,
// app/settings_io.cpp), the `settings` object of the stats and bench JSON and
// `restir render --print-settings` (app/settings_io.cpp). A new setting is one line in its
// struct's visit plus its use. Parsing and formatting are shared here, so a value means the same
// everywhere and every front end rejects the same values (NaN and out-of-range included).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace restir::settings {

// When a changed value takes effect.
enum class Apply : uint8_t {
  Live,    // between two frames (Renderer::applySettings)
  Resize,  // with a new Renderer at the new size (the viewer resizes its window)
  Reload,  // the scene is loaded again (scene file, light count, environment, camera)
  Launch,  // only when the program starts (output files, device, validation): command line only
};

struct Info {
  std::string_view name;  // kebab-case: `--name` on the command line, `set name` in viewer scripts, the JSON key
  std::string_view help;  // one line: meaning and effect
  std::string_view unit = {};  // "px", "degrees", "frames", ... (empty: a count, ratio or name)
  Apply apply = Apply::Live;
};

// Inclusive bounds of a numeric setting: the command line, scripts and the viewer's widgets all
// accept exactly [lo, hi].
template <typename T>
struct Range {
  T lo;
  T hi;
};

// One named value of an enum setting.
template <typename E>
struct Choice {
  std::string_view name;
  E value;
};
template <typename E>
using Choices = std::span<const Choice<E>>;

// ---- Parsing and formatting (the one definition of what a value may be) ----------------------
// Each parse returns an empty string on success, else a one-line reason ("expected an integer in
// 1..1024, got 'x'"); `out` is left unchanged on failure.

std::string parse(std::string_view text, uint32_t& out, Range<uint32_t> range);
std::string parse(std::string_view text, int32_t& out, Range<int32_t> range);
std::string parse(std::string_view text, float& out, Range<float> range);  // finite only
std::string parseSwitch(std::string_view text, bool& out);                  // on|off (also true/false, 1/0)

std::string format(uint32_t v);
std::string format(int32_t v);
std::string format(float v);  // shortest text that parses back to the same float
std::string format(bool v);   // "on" / "off"
std::string rangeText(Range<uint32_t> r);
std::string rangeText(Range<int32_t> r);
std::string rangeText(Range<float> r);

template <typename E>
std::string choicesText(Choices<E> choices) {
  std::string s;
  for (const Choice<E>& c : choices) {
    if (!s.empty()) s += '|';
    s += c.name;
  }
  return s;
}

template <typename E>
std::string parseChoice(std::string_view text, E& out, Choices<E> choices) {
  for (const Choice<E>& c : choices) {
    if (c.name.size() == text.size()) {
      bool same = true;
      for (size_t i = 0; i < text.size() && same; ++i) {
        const char a = text[i] >= 'A' && text[i] <= 'Z' ? char(text[i] - 'A' + 'a') : text[i];
        same = a == c.name[i];
      }
      if (same) {
        out = c.value;
        return {};
      }
    }
  }
  std::string error = "expected one of ";
  error += choicesText(choices);
  error += ", got '";
  error += text;
  error += "'";
  return error;
}

template <typename E>
std::string formatChoice(E value, Choices<E> choices) {
  for (const Choice<E>& c : choices) {
    if (c.value == value) return std::string(c.name);
  }
  return "?";
}

// ---- Visitors ----------------------------------------------------------------------------------
// A visitor has operator() for uint32_t/int32_t/float (with a Range), bool, enums (with Choices)
// and std::string fields, and `group(key, title, nested)`. Deriving from Recurse gives the usual
// group: visit the nested struct's fields in place.
template <typename Derived>
struct Recurse {
  template <typename S>
  void group(std::string_view /*key*/, std::string_view /*title*/, S& nested) {
    nested.visit(static_cast<Derived&>(*this));
  }
};

// Calls f(const Info&) for every declaration, in order, groups flattened: what a test walks.
template <typename F>
struct ForEachInfo : Recurse<ForEachInfo<F>> {
  F f;
  explicit ForEachInfo(F fn) : f(fn) {}
  template <typename T, typename Extra>
  void operator()(T&, const Info& info, const Extra&) { f(info); }
  template <typename T>
  void operator()(T&, const Info& info) { f(info); }
};

template <typename S, typename F>
void forEachInfo(S& s, F f) {
  ForEachInfo<F> v(f);
  s.visit(v);
}

}  // namespace restir::settings
