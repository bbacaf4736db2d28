// quadsim sweep: grid of runs over mass, wind, controller, actuation and seed. (Placeholder until the studies are written.)
#include <cstdio>

#include "apps/cli.h"

namespace quadsim {

void AddSweepCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("sweep", "grid of runs over mass, wind, controller, actuation and seed (not yet implemented)");
  cmd->callback([exit_code] {
    std::fprintf(stderr, "quadsim sweep: not yet implemented\n");
    *exit_code = kExitInternal;
  });
}

}  // namespace quadsim
