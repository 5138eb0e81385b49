// The commit the binary was built from: the short hash, "-dirty" when its sources differed from
// it, "unknown" without git (cmake/version.cmake).
#pragma once

namespace restir::app {

const char* buildCommit();

}  // namespace restir::app
