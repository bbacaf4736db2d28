// Loads the video module (apps/render/video_session.h) on the first run that asks for a video.
// The module is, in this order:
//   1. the file named by $QUADSIM_VIDEO_MODULE, when set and not empty (nothing else is tried);
//   2. <folder of the executable>/<bin-to-lib>/quadsim/libquadsim_video.so, where <bin-to-lib>
//      is the install's relative path from its bin to its lib folder (../lib): an installed
//      quadsim, and the binaries of a build folder (build/apps, build/tests -> build/lib/quadsim);
//   3. <folder of the executable>/libquadsim_video.so.
// A module that cannot be found or loaded is an error naming every place looked at: the run
// fails with status "error" (quadsim run: exit 1, nothing written).
#ifndef QUADSIM_APPS_RUN_VIDEO_MODULE_H_
#define QUADSIM_APPS_RUN_VIDEO_MODULE_H_

#include <memory>
#include <stdexcept>
#include <string>

#include "apps/render/video_session.h"

namespace quadsim {

struct VideoModuleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A new session of the module (loaded once per process, never unloaded). Throws
// VideoModuleError when the module is missing or refuses, std::runtime_error when the session
// cannot start (e.g. the video file cannot be created).
std::unique_ptr<VideoSession> OpenVideoSession(const mjModel* m, const VideoSessionConfig& config);

}  // namespace quadsim

#endif  // QUADSIM_APPS_RUN_VIDEO_MODULE_H_
