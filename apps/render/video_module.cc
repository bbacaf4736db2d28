// libquadsim_video.so: the renderer and the encoder behind VideoSession (apps/render/video_session.h),
// loaded by the quadsim binary only for a run with video.
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <libavutil/log.h>
}

#include "apps/render/renderer.h"
#include "apps/render/video.h"
#include "apps/render/video_session.h"

namespace quadsim {
namespace {

class Session : public VideoSession {
 public:
  Session(const mjModel* m, const VideoSessionConfig& c)
      : last_frame_path_(c.last_frame_path), desired_(c.desired_W) {
    renderer_ = std::make_unique<Renderer>(m, c.width, c.height);
    CameraSpec cam;
    cam.name = c.camera;
    renderer_->SetCamera(cam);
    VideoOptions vo;
    vo.fps = c.fps;
    vo.crf = c.crf;
    writer_ = std::make_unique<VideoWriter>(c.video_path, c.width, c.height, vo);
  }

  void Frame(mjData* d, const Eigen::Vector3d& p_W, const std::vector<std::string>& left,
             const std::vector<std::string>& right) override {
    flown_.push_back(p_W);
    renderer_->SetPaths(desired_, flown_);
    writer_->WriteFrame(renderer_->Render(d, left, right));
    ++frames_;
  }

  void Finish() override {
    std::string error;
    if (!writer_->Close(&error)) throw std::runtime_error("video: " + error);
    if (!last_frame_path_.empty() && frames_ > 0 &&
        !renderer_->WritePng(last_frame_path_, &error)) {
      throw std::runtime_error("last frame: " + error);
    }
  }

 private:
  std::string last_frame_path_;
  std::vector<Eigen::Vector3d> desired_, flown_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<VideoWriter> writer_;
  int frames_ = 0;
};

}  // namespace
}  // namespace quadsim

extern "C" __attribute__((visibility("default"))) quadsim::VideoSession*
quadsim_video_session_create(int abi, const mjModel* m, const quadsim::VideoSessionConfig& config,
                             std::string* error) {
  if (abi != quadsim::kVideoModuleAbi) {
    *error = "the video module was built for another quadsim (interface " +
             std::to_string(quadsim::kVideoModuleAbi) + ", asked for " + std::to_string(abi) +
             ")";
    return nullptr;
  }
  // libavcodec/libx264 log every encoder's settings to stderr; only errors matter to a user.
  static std::once_flag quiet;
  std::call_once(quiet, [] { av_log_set_level(AV_LOG_ERROR); });
  try {
    return new quadsim::Session(m, config);
  } catch (const std::exception& e) {
    *error = e.what();
    return nullptr;
  }
}
