// The video of a run behind a plain interface, so that the renderer (OSMesa, LLVM) and the encoder
// (libav*) live in a module, libquadsim_video.so, that the quadsim binary loads with dlopen only
// when a video is asked for (apps/run/video_module.h): a headless run, `--help` and the studies
// never map those libraries. This header includes neither.
//
// The module and the binary are built together from one tree (same compiler, same C++ library),
// so C++ types and exceptions cross the boundary; kVideoModuleAbi guards against a stale module.
#ifndef QUADSIM_APPS_RENDER_VIDEO_SESSION_H_
#define QUADSIM_APPS_RENDER_VIDEO_SESSION_H_

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

namespace quadsim {

struct VideoSessionConfig {
  int width = 640, height = 480;  // pixels (even)
  std::string camera = "chase";   // CameraSpec::name
  double fps = 30.0;
  int crf = 23;                   // H.264 quality
  std::string video_path;         // MP4, written via a temporary file and rename
  std::string last_frame_path;    // PNG of the last frame (none when empty)
  std::vector<Eigen::Vector3d> desired_W;  // the desired path drawn in every frame [m]
};

class VideoSession {
 public:
  virtual ~VideoSession() = default;
  // Renders the scene of `d` with the flown trail extended to `p_W` and the HUD lines (a tab
  // splits label and value), and encodes the frame. Throws std::runtime_error.
  virtual void Frame(mjData* d, const Eigen::Vector3d& p_W, const std::vector<std::string>& left,
                     const std::vector<std::string>& right) = 0;
  // Closes the video and writes the last frame's PNG. Throws std::runtime_error.
  virtual void Finish() = 0;
};

// Bumped whenever VideoSessionConfig or VideoSession change.
constexpr int kVideoModuleAbi = 1;
// The module's one exported symbol, of type VideoSessionCreateFn: a new session, or nullptr with
// the reason in *error.
constexpr const char* kVideoModuleEntry = "quadsim_video_session_create";
using VideoSessionCreateFn = VideoSession* (*)(int abi, const mjModel* m,
                                               const VideoSessionConfig& config,
                                               std::string* error);
// The module's file name.
constexpr const char* kVideoModuleFile = "libquadsim_video.so";

}  // namespace quadsim

#endif  // QUADSIM_APPS_RENDER_VIDEO_SESSION_H_
