// The command line: subcommands render (the default), bench, view, devices and compare, with
// every option generated from the settings declarations (app/options.h, core/settings.h).
#pragma once

#include <CLI/CLI.hpp>

#include "app/options.h"

namespace restir::app {

// Adds one CLI11 option per declaration of `s` (and its groups) to `command`, parsed and
// range-checked by core/settings.h; help shows range, unit and the current value as default.
template <typename S>
void addSettingsOptions(CLI::App* command, S& s);

struct CommandLine {
  CLI::App app;
  RenderCommandOptions render;
  BenchCommandOptions bench;
  ViewCommandOptions view;
  std::string compareTest, compareReference, compareHeatmap, compareJson;
  bool compareLuminance = false;
  CLI::App* renderCommand = nullptr;
  CLI::App* benchCommand = nullptr;
  CLI::App* viewCommand = nullptr;
  CLI::App* devicesCommand = nullptr;
  CLI::App* compareCommand = nullptr;

  // `viewer`: whether this build has `restir view` (restir-headless has not).
  explicit CommandLine(bool viewer);
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;
};

}  // namespace restir::app
