// Where quadsim finds its shipped data at run time: the default model, the gains files and the
// scenario folder (docs/contracts.md, "Where the shipped data is found").
//
// The data folder has the source tree's layout (models/, apps/scenarios/, apps/gains/,
// apps/studies/). No path is compiled in; the folder is, in this order:
//   1. $QUADSIM_DATA_DIR, when set and not empty;
//   2. <folder of the executable>/../share/quadsim (an installed quadsim), when it holds models/;
//   3. the source tree named by the file `quadsim-source-dir` that CMake writes at the top of
//      the build folder, found by walking up from the executable's folder (binaries run from a
//      build folder: quadsim, the tests, the benchmarks).
// If none applies, (2) is returned, so that messages name the installed location.
#ifndef QUADSIM_APPS_IO_DATA_DIR_H_
#define QUADSIM_APPS_IO_DATA_DIR_H_

#include <string>

namespace quadsim {

// The data folder, without a trailing '/'. Computed once per process.
const std::string& DataDir();

// The same lookup, uncached, for tests: `env` stands for $QUADSIM_DATA_DIR (null: unset) and
// `exe` for the executable's path.
std::string FindDataDir(const char* env, const std::string& exe);

}  // namespace quadsim

#endif  // QUADSIM_APPS_IO_DATA_DIR_H_
