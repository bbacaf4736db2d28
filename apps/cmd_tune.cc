// quadsim tune: particle swarm optimisation of controller gains (thesis 4.3). (Placeholder until the studies are written.)
#include <cstdio>

#include "apps/cli.h"

namespace quadsim {

void AddTuneCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("tune", "particle swarm optimisation of controller gains (thesis 4.3) (not yet implemented)");
  cmd->callback([exit_code] {
    std::fprintf(stderr, "quadsim tune: not yet implemented\n");
    *exit_code = kExitInternal;
  });
}

}  // namespace quadsim
