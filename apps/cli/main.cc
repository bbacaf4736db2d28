// quadsim: the command-line app. Subcommands live in apps/cmd_*.cc (see apps/cli/cli.h).
#include <cstdio>
#include <exception>
#include <string>

#include <mujoco/mujoco.h>

#include "apps/cli/cli.h"
#include "apps/cli/guard.h"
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
  // An interrupt or a crashing control law removes the partial outputs and says so.
  quadsim::InstallSignalGuard();
  CLI::App app{"quadsim: MuJoCo quadrotor simulator with backstepping sliding-mode control"};
  app.require_subcommand(1);
  // quadsim's version and the MuJoCo library it runs on (mj_version: 222 is 2.2.2)
  app.set_version_flag("--version", [] {
    const int v = mj_version();
    return std::string("quadsim ") + QUADSIM_VERSION + " (MuJoCo " + std::to_string(v / 100) +
           "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10) + ")";
  });
  int exit_code = quadsim::kExitOk;
  for (quadsim::AddCommandFn add : kCommands) add(app, &exit_code);
  // A first word that is no subcommand (`quadsim fly s.yaml`) is named as such; CLI11 would
  // only say that a subcommand is required or that the words were not expected.
  bool known = argc < 2 || argv[1][0] == '-';
  std::string names;
  for (const CLI::App* c : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + c->get_name();
    known = known || c->get_name() == argv[1];
  }
  if (!known) {
    std::fprintf(stderr, "quadsim: unknown subcommand '%s' (subcommands: %s; quadsim --help)\n",
                 quadsim::EscapeControl(argv[1]).c_str(), names.c_str());
    return quadsim::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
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
