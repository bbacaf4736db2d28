#include "apps/render/renderer.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
#include <libavutil/imgutils.h>
}

namespace quadsim {
namespace {

// Splits HUD lines into mjr_overlay's two columns: text before a tab goes to the first column,
// the rest to the second. Lines without a tab are all first column.
void SplitColumns(const std::vector<std::string>& lines, std::string* col1, std::string* col2) {
  col1->clear();
  col2->clear();
  for (size_t i = 0; i < lines.size(); ++i) {
    if (i > 0) {
      *col1 += '\n';
      *col2 += '\n';
    }
    const size_t tab = lines[i].find('\t');
    if (tab == std::string::npos) {
      *col1 += lines[i];
    } else {
      *col1 += lines[i].substr(0, tab);
      *col2 += lines[i].substr(tab + 1);
    }
  }
}

// Index of the first body whose first joint is free, -1 if none.
int FirstFreeBody(const mjModel* m) {
  for (int b = 1; b < m->nbody; ++b) {
    const int j = m->body_jntadr[b];
    if (m->body_jntnum[b] > 0 && m->jnt_type[j] == mjJNT_FREE) return b;
  }
  return -1;
}

void SetError(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
}

}  // namespace

Renderer::Renderer(const mjModel* m, int width, int height, const RenderOptions& options)
    : width_(width), height_(height), options_(options) {
  if (m == nullptr) throw std::invalid_argument("Renderer: null mjModel");
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("Renderer: image size must be positive, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  if (options.max_path_segments < 0) {
    throw std::invalid_argument("Renderer: max_path_segments must be >= 0");
  }

  // own model copy with an off-screen buffer of exactly the requested size
  m_ = mj_copyModel(nullptr, m);
  if (m_ == nullptr) throw std::runtime_error("Renderer: mj_copyModel failed");
  m_->vis.global.offwidth = width;
  m_->vis.global.offheight = height;
  m_->vis.quality.offsamples = std::max(0, options.multisamples);
  m_->vis.quality.shadowsize = std::max(64, options.shadow_size);

  // OSMesa context: RGBA, 24 depth bits, 8 stencil bits, no accumulation buffer
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (ctx == nullptr) {
    mj_deleteModel(m_);
    throw std::runtime_error("Renderer: OSMesaCreateContextExt failed (is libOSMesa working?)");
  }
  osmesa_ = ctx;
  // the window buffer is not drawn into (MuJoCo renders into its off-screen FBO); a small one
  // suffices to make the context current
  constexpr int kWindowSize = 16;
  osmesa_buffer_.assign(static_cast<size_t>(kWindowSize) * kWindowSize * 4, 0);
  if (!OSMesaMakeCurrent(ctx, osmesa_buffer_.data(), GL_UNSIGNED_BYTE, kWindowSize,
                         kWindowSize)) {
    OSMesaDestroyContext(ctx);
    mj_deleteModel(m_);
    throw std::runtime_error("Renderer: OSMesaMakeCurrent failed");
  }

  mjv_defaultOption(&opt_);
  mjv_defaultCamera(&cam_);
  mjv_defaultScene(&scn_);
  mjr_defaultContext(&con_);
  // model geoms plus decorations, plus the two paths
  const int maxgeom = std::max(1000, m_->ngeom * 2 + 100) + 2 * options.max_path_segments;
  mjv_makeScene(m_, &scn_, maxgeom);
  mjr_makeContext(m_, &con_, options.font_scale);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN || con_.offWidth < width ||
      con_.offHeight < height) {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(ctx);
    mj_deleteModel(m_);
    throw std::runtime_error("Renderer: MuJoCo off-screen buffer unavailable or too small");
  }
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  gl_renderer_ = renderer != nullptr ? renderer : "unknown";

  scn_.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  scn_.flags[mjRND_REFLECTION] = options.reflection ? 1 : 0;
  scn_.flags[mjRND_SKYBOX] = options.skybox ? 1 : 0;

  rgb_.assign(static_cast<size_t>(width) * height * 3, 0);
  rgb_bottom_up_.assign(rgb_.size(), 0);
  SetCamera(camera_);
}

Renderer::~Renderer() {
  if (osmesa_ != nullptr) {
    MakeCurrent();
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(static_cast<OSMesaContext>(osmesa_));
  }
  if (m_ != nullptr) mj_deleteModel(m_);
}

void Renderer::MakeCurrent() const {
  // OSMesa keeps the current context per thread; another Renderer may have been current here
  if (OSMesaGetCurrentContext() != static_cast<OSMesaContext>(osmesa_)) {
    if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(osmesa_),
                           const_cast<uint8_t*>(osmesa_buffer_.data()), GL_UNSIGNED_BYTE, 16,
                           16)) {
      throw std::runtime_error("Renderer: OSMesaMakeCurrent failed");
    }
  }
}

void Renderer::SetCamera(const CameraSpec& camera) {
  int track = -1;
  if (!camera.track_body.empty()) {
    track = mj_name2id(m_, mjOBJ_BODY, camera.track_body.c_str());
    if (track < 0) {
      throw std::invalid_argument("Renderer: camera track_body '" + camera.track_body +
                                  "' is not a body of the model");
    }
  } else {
    track = FirstFreeBody(m_);
  }
  camera_ = camera;
  track_body_ = track;

  const int camid = camera.name.empty() ? -1 : mj_name2id(m_, mjOBJ_CAMERA, camera.name.c_str());
  mjv_defaultCamera(&cam_);
  if (camid >= 0) {
    cam_.type = mjCAMERA_FIXED;
    cam_.fixedcamid = camid;
  } else {
    // free camera whose look-at point we move to the tracked body at every frame (rather than
    // mjCAMERA_TRACKING, whose smoothing depends on how often frames are rendered)
    cam_.type = mjCAMERA_FREE;
    cam_.distance = camera.distance_m;
    cam_.azimuth = camera.azimuth_deg;
    cam_.elevation = camera.elevation_deg;
  }
}

void Renderer::SetPaths(const std::vector<Eigen::Vector3d>& desired_W,
                        const std::vector<Eigen::Vector3d>& flown_W) {
  desired_W_ = desired_W;
  flown_W_ = flown_W;
}

void Renderer::UpdateFreeCamera(const mjData* d) {
  Eigen::Vector3d lookat = camera_.lookat_offset_W;
  if (track_body_ >= 0) {
    lookat += Eigen::Vector3d(d->xpos[3 * track_body_], d->xpos[3 * track_body_ + 1],
                              d->xpos[3 * track_body_ + 2]);
  }
  for (int i = 0; i < 3; ++i) cam_.lookat[i] = lookat[i];
}

void Renderer::AddPath(const std::vector<Eigen::Vector3d>& path_W,
                       const std::array<float, 4>& rgba) {
  const int npoints = static_cast<int>(path_W.size());
  if (npoints < 2 || options_.max_path_segments == 0) return;
  // decimate evenly: at most max_path_segments segments, first and last points kept
  const int nseg = std::min(npoints - 1, options_.max_path_segments);
  const bool line = options_.path_style == PathStyle::kLine;
  const int type = line ? mjGEOM_LINE : mjGEOM_CAPSULE;
  const double width = line ? options_.line_width_px : options_.capsule_radius_m;
  int prev = 0;
  for (int s = 1; s <= nseg; ++s) {
    const int next = static_cast<int>((static_cast<long long>(s) * (npoints - 1)) / nseg);
    if (scn_.ngeom >= scn_.maxgeom) return;
    const Eigen::Vector3d& a = path_W[prev];
    const Eigen::Vector3d& b = path_W[next];
    prev = next;
    if (!a.allFinite() || !b.allFinite()) continue;
    // a zero-length connector has no direction: skip it
    if ((b - a).squaredNorm() < 1e-18) continue;
    mjvGeom* g = scn_.geoms + scn_.ngeom;
    mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba.data());
    mjv_makeConnector(g, type, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
    g->category = mjCAT_DECOR;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    g->emission = line ? 1.0f : 0.3f;
    ++scn_.ngeom;
  }
}

const std::vector<uint8_t>& Renderer::Render(mjData* d, const std::vector<std::string>& hud_left,
                                             const std::vector<std::string>& hud_right) {
  if (d == nullptr) throw std::invalid_argument("Renderer::Render: null mjData");
  MakeCurrent();
  if (cam_.type == mjCAMERA_FREE) UpdateFreeCamera(d);
  mjv_updateScene(m_, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  AddPath(desired_W_, options_.desired_rgba);
  AddPath(flown_W_, options_.flown_rgba);

  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scn_, &con_);
  std::string col1, col2;
  if (!hud_left.empty()) {
    SplitColumns(hud_left, &col1, &col2);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, col1.c_str(),
                col2.empty() ? nullptr : col2.c_str(), &con_);
  }
  if (!hud_right.empty()) {
    SplitColumns(hud_right, &col1, &col2);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, col1.c_str(),
                col2.empty() ? nullptr : col2.c_str(), &con_);
  }
  mjr_readPixels(rgb_bottom_up_.data(), nullptr, viewport, &con_);

  // OpenGL rows are bottom-up: flip
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb_.data() + row * y, rgb_bottom_up_.data() + row * (height_ - 1 - y), row);
  }
  return rgb_;
}

bool Renderer::WritePng(const std::string& path, std::string* error) const {
  return WritePngRgb24(path, rgb_.data(), width_, height_, error);
}

bool WritePngRgb24(const std::string& path, const uint8_t* rgb, int width, int height,
                   std::string* error) {
  if (rgb == nullptr || width <= 0 || height <= 0) {
    SetError(error, "WritePngRgb24: empty image");
    return false;
  }
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_PNG);
  if (codec == nullptr) {
    SetError(error, "WritePngRgb24: libavcodec has no PNG encoder");
    return false;
  }
  AVCodecContext* ctx = avcodec_alloc_context3(codec);
  AVFrame* frame = av_frame_alloc();
  AVPacket* pkt = av_packet_alloc();
  bool ok = false;
  std::string message;
  const std::string tmp_path = path + ".tmp";
  do {
    if (ctx == nullptr || frame == nullptr || pkt == nullptr) {
      message = "out of memory";
      break;
    }
    ctx->width = width;
    ctx->height = height;
    ctx->pix_fmt = AV_PIX_FMT_RGB24;
    ctx->time_base = AVRational{1, 1};
    if (avcodec_open2(ctx, codec, nullptr) < 0) {
      message = "cannot open the PNG encoder";
      break;
    }
    frame->format = AV_PIX_FMT_RGB24;
    frame->width = width;
    frame->height = height;
    // point the frame at the caller's pixels (the encoder only reads them)
    av_image_fill_arrays(frame->data, frame->linesize, rgb, AV_PIX_FMT_RGB24, width, height, 1);
    if (avcodec_send_frame(ctx, frame) < 0 || avcodec_send_frame(ctx, nullptr) < 0 ||
        avcodec_receive_packet(ctx, pkt) < 0) {
      message = "PNG encoding failed";
      break;
    }
    FILE* f = std::fopen(tmp_path.c_str(), "wb");
    if (f == nullptr) {
      message = "cannot open " + tmp_path + " for writing";
      break;
    }
    const bool written = std::fwrite(pkt->data, 1, pkt->size, f) == static_cast<size_t>(pkt->size);
    const bool closed = std::fclose(f) == 0;
    if (!written || !closed) {
      std::remove(tmp_path.c_str());
      message = "cannot write " + tmp_path;
      break;
    }
    if (std::rename(tmp_path.c_str(), path.c_str()) != 0) {
      std::remove(tmp_path.c_str());
      message = "cannot rename " + tmp_path + " to " + path;
      break;
    }
    ok = true;
  } while (false);
  av_packet_free(&pkt);
  av_frame_free(&frame);
  avcodec_free_context(&ctx);
  if (!ok) SetError(error, "WritePngRgb24(" + path + "): " + message);
  return ok;
}

}  // namespace quadsim
