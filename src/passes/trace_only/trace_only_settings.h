// The bare-trace mode (RendererSettings::traceOnly, `--trace-only`): which kind of ray
// trace_only_pass.h traces instead of the lighting passes.
#pragma once

#include "core/settings.h"

namespace restir::passes {

enum class TraceOnly { Off, Primary, Shadow, Random };
inline constexpr settings::Choice<TraceOnly> kTraceOnlyChoices[] = {
    {"off", TraceOnly::Off}, {"primary", TraceOnly::Primary}, {"shadow", TraceOnly::Shadow}, {"random", TraceOnly::Random}};

}  // namespace restir::passes
