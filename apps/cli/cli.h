// The quadsim command line: one subcommand per file (apps/cmd_<name>.cc), each adding itself to
// the CLI11 app with a function declared here and listed in kCommands (apps/cli/main.cc).
//
// To add a subcommand `foo`: write apps/cmd_foo.cc with
//   void AddFooCommand(CLI::App& app, int* exit_code) {
//     auto* cmd = app.add_subcommand("foo", "what it does");
//     auto opts = std::make_shared<FooOptions>();   // options outlive this function
//     cmd->add_option(...);
//     cmd->callback([opts, exit_code] { *exit_code = RunFoo(*opts); });
//   }
// declare it below and append it to kCommands in apps/cli/main.cc.
//
// Exit status convention (docs/contracts.md): 0 finished, 2 bad input, 1 internal error. A callback may
// also throw ScenarioError (-> 2) or any std::exception (-> 1); main prints the message.
#ifndef QUADSIM_APPS_CLI_H_
#define QUADSIM_APPS_CLI_H_

#include <string>

#include <CLI/CLI.hpp>

namespace quadsim {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

using AddCommandFn = void (*)(CLI::App& app, int* exit_code);

// quadsim run SCENARIO.yaml [--out DIR] [--no-video] [--set key=value ...] [--quiet]
void AddRunCommand(CLI::App& app, int* exit_code);
// quadsim sweep SWEEP.yaml / compare / tune TUNE.yaml (studies, apps/cmd_{sweep,compare,tune}.cc)
void AddSweepCommand(CLI::App& app, int* exit_code);
void AddCompareCommand(CLI::App& app, int* exit_code);
void AddTuneCommand(CLI::App& app, int* exit_code);

// `--time-limit SECONDS` on run, sweep, compare and tune: the wall-clock time one call into a
// control-law library may take (default kDefaultLawCallTimeLimit, apps/study/studies.h; 0:
// none; docs/own-law.md).
void AddTimeLimitOption(CLI::App* cmd, double* seconds);

}  // namespace quadsim

#endif  // QUADSIM_APPS_CLI_H_
