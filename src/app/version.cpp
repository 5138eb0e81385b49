// The build's commit stamp (version.h); the only file that includes the generated header.
#include "app/version.h"

#include "restir_version.h"

namespace restir::app {

const char* buildCommit() { return RESTIR_GIT_COMMIT; }

}  // namespace restir::app
