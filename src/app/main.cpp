// restir: command line. `restir render` (the default), `restir bench`, `restir view`, `restir devices`, `restir compare`.
#include <csignal>
#include <cstdio>
#include <exception>

#include "app/cli.h"
#include "app/commands.h"
#include "app/settings_io.h"
#include "core/error.h"

// restir-headless is built without the viewer (no GLFW/X11 at run time).
#ifndef RESTIR_HAVE_VIEWER
#define RESTIR_HAVE_VIEWER 0
#endif

int main(int argc, char** argv) {
  using namespace restir;
  // Past a file-size limit (ulimit -f) write() then fails with EFBIG, which the writers report,
  // instead of SIGXFSZ killing the process with a partial file left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  app::CommandLine cli(RESTIR_HAVE_VIEWER != 0);
  try {
    cli.app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "restir: %s (see --help)\n", e.what());
    return 2;
  }

  try {
    if (cli.app.got_subcommand(cli.viewCommand)) {
#if RESTIR_HAVE_VIEWER
      return app::runView(cli.view);
#else
      std::fprintf(stderr, "restir: this build has no viewer (use restir)\n");
      return 2;
#endif
    }
    if (cli.app.got_subcommand(cli.devicesCommand)) return app::runDevices();
    if (cli.app.got_subcommand(cli.benchCommand)) return app::runBench(cli.bench);
    if (cli.app.got_subcommand(cli.compareCommand)) {
      return app::runCompare(cli.compareTest, cli.compareReference, cli.compareHeatmap, cli.compareJson,
                             cli.compareLuminance);
    }
    if (cli.render.printSettings) {
      std::fputs(app::settingsFlags(cli.render.frame).c_str(), stdout);
      return 0;
    }
    return app::runRender(cli.render);
  } catch (const Error& e) {
    std::fprintf(stderr, "restir: %s\n", e.what());
    return e.exitCode();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "restir: out of host memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "restir: internal error: %s\n", e.what());
    return 1;
  }
}
