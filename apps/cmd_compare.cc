// quadsim compare: BSMC vs SMC vs BSC on the circle (thesis Table 5-5). (Placeholder until the studies are written.)
#include <cstdio>

#include "apps/cli.h"

namespace quadsim {

void AddCompareCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("compare", "BSMC vs SMC vs BSC on the circle (thesis Table 5-5) (not yet implemented)");
  cmd->callback([exit_code] {
    std::fprintf(stderr, "quadsim compare: not yet implemented\n");
    *exit_code = kExitInternal;
  });
}

}  // namespace quadsim
