// Parsing and formatting of setting values (settings.h): shared by the command line, viewer
// scripts and the JSON writers.
#include "core/settings.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

namespace restir::settings {
namespace {

template <typename T>
std::string parseInteger(std::string_view text, T& out, Range<T> range) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    return fmt::format("expected an integer in {}..{}, got '{}'", range.lo, range.hi, text);
  }
  if (value < range.lo || value > range.hi) {
    return fmt::format("{} is outside {}..{}", text, range.lo, range.hi);
  }
  out = value;
  return {};
}

}  // namespace

std::string parse(std::string_view text, uint32_t& out, Range<uint32_t> range) { return parseInteger(text, out, range); }
std::string parse(std::string_view text, int32_t& out, Range<int32_t> range) { return parseInteger(text, out, range); }

std::string parse(std::string_view text, float& out, Range<float> range) {
  const std::string s(text);
  char* end = nullptr;
  const float value = s.empty() ? 0.0f : std::strtof(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    return fmt::format("expected a number in {}, got '{}'", rangeText(range), text);
  }
  if (!std::isfinite(value)) return fmt::format("expected a finite number in {}, got '{}'", rangeText(range), text);
  if (value < range.lo || value > range.hi) return fmt::format("{} is outside {}", text, rangeText(range));
  out = value;
  return {};
}

std::string parseSwitch(std::string_view text, bool& out) {
  if (text == "on" || text == "true" || text == "1") {
    out = true;
    return {};
  }
  if (text == "off" || text == "false" || text == "0") {
    out = false;
    return {};
  }
  return fmt::format("expected on or off, got '{}'", text);
}

std::string format(uint32_t v) { return std::to_string(v); }
std::string format(int32_t v) { return std::to_string(v); }
std::string format(float v) { return fmt::format("{}", v); }  // fmt prints the shortest round-trip form
std::string format(bool v) { return v ? "on" : "off"; }

std::string rangeText(Range<uint32_t> r) { return fmt::format("{}..{}", r.lo, r.hi); }
std::string rangeText(Range<int32_t> r) { return fmt::format("{}..{}", r.lo, r.hi); }
std::string rangeText(Range<float> r) { return fmt::format("[{}, {}]", r.lo, r.hi); }

}  // namespace restir::settings
