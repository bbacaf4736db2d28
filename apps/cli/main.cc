// quadsim: the command-line app. Subcommands live in apps/cmd_*.cc (see apps/cli/cli.h).
#include <cstdio>
#include <exception>

#include "apps/cli/cli.h"
#include "apps/io/scenario.h"

namespace {

// Every subcommand, in the order `quadsim --help` lists them.
constexpr quadsim::AddCommandFn kCommands[] = {
    quadsim::AddRunCommand,
    quadsim::AddSweepCommand,
    quadsim::AddCompareCommand,
    quadsim::AddTuneCommand,
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quadsim: MuJoCo quadrotor simulator with backstepping sliding-mode control"};
  app.require_subcommand(1);
  int exit_code = quadsim::kExitOk;
  for (quadsim::AddCommandFn add : kCommands) add(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return quadsim::kExitBadInput;
  } catch (const quadsim::ScenarioError& e) {
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    return quadsim::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    return quadsim::kExitInternal;
  }
  return exit_code;
}
