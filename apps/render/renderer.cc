#include "apps/render/renderer.h"

#include <GL/osmesa.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "apps/io/write_error.h"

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

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// True when body b is `root` or one of its descendants.
bool InSubtree(const mjModel* m, int b, int root) {
  while (b > 0) {
    if (b == root) return true;
    b = m->body_parentid[b];
  }
  return root == 0;
}

// Unit view direction of a MuJoCo free camera (engine_vis_visualize.c) and its image up/right.
void FreeCameraAxes(double azimuth_deg, double elevation_deg, Eigen::Vector3d* forward,
                    Eigen::Vector3d* up, Eigen::Vector3d* right) {
  const double ca = std::cos(azimuth_deg * kDeg), sa = std::sin(azimuth_deg * kDeg);
  const double ce = std::cos(elevation_deg * kDeg), se = std::sin(elevation_deg * kDeg);
  *forward = Eigen::Vector3d(ce * ca, ce * sa, se);
  *up = Eigen::Vector3d(-se * ca, -se * sa, ce);
  *right = forward->cross(*up);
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
  if (options.slices > 0) m_->vis.quality.numslices = std::max(6, options.slices);
  if (options.stacks > 0) m_->vis.quality.numstacks = std::max(4, options.stacks);
  int font_scale = options.font_scale;
  if (font_scale <= 0) {
    font_scale = height <= 540 ? mjFONTSCALE_100 : height <= 900 ? mjFONTSCALE_150
                                                                 : mjFONTSCALE_200;
  }
  line_width_ = options.line_width_px > 0 ? options.line_width_px
                                          : std::max(1.0, std::round(2.0 * height / 480.0));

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
  // model geoms plus decorations, plus the two paths, the set-point marker and rotor decorations
  const int maxgeom =
      std::max(1000, m_->ngeom * 2 + 100) + 3 * options.max_path_segments + 8 + 20 * m_->nu;
  mjv_makeScene(m_, &scn_, maxgeom);
  mjr_makeContext(m_, &con_, font_scale);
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

  shadows_ = options.shadows == RenderOptions::Shadows::kOn ||
             (options.shadows == RenderOptions::Shadows::kAuto &&
              static_cast<long>(width) * height <= 640L * 480L);
  scn_.flags[mjRND_SHADOW] = shadows_ ? 1 : 0;
  scn_.flags[mjRND_REFLECTION] = options.reflection ? 1 : 0;
  scn_.flags[mjRND_SKYBOX] = options.skybox ? 1 : 0;

  rgb_.assign(static_cast<size_t>(width) * height * 3, 0);
  rgb_bottom_up_.assign(rgb_.size(), 0);

  // Rotors: actuators that act on a site. Radius, height and colour from the largest cylinder
  // geom of the site's body centred over the site (horizontally within its own radius, and within
  // two radii above or below: the rotor disc), if any. Relative to the disc, so a 45 mm micro
  // rotor does not pick its neighbour's disc 60 mm away.
  if (options.rotor_decor) {
    for (int i = 0; i < m_->nu; ++i) {
      if (m_->actuator_trntype[i] != mjTRN_SITE) continue;
      Rotor r;
      r.actuator = i;
      r.site = m_->actuator_trnid[2 * i];
      const double g5 = m_->actuator_gear[6 * i + 5];
      // yaw reaction +K_D Omega^2 on the airframe (gear[5] > 0): the rotor spins about -z
      r.spin = g5 > 0 ? -1.0 : g5 < 0 ? 1.0 : 0.0;
      const int body = m_->site_bodyid[r.site];
      const Eigen::Vector3d sp(m_->site_pos + 3 * r.site);
      double best = 0.0;
      for (int g = 0; g < m_->ngeom; ++g) {
        if (m_->geom_bodyid[g] != body || m_->geom_type[g] != mjGEOM_CYLINDER) continue;
        const Eigen::Vector3d gp(m_->geom_pos + 3 * g);
        const double radius = m_->geom_size[3 * g];
        if ((gp - sp).head<2>().norm() > radius || std::abs(gp.z() - sp.z()) > 2.0 * radius ||
            radius <= best) {
          continue;
        }
        best = m_->geom_size[3 * g];
        r.radius = best;
        r.height = (gp - sp).norm() + m_->geom_size[3 * g + 1];
        const float* c = m_->geom_rgba + 4 * g;
        const int mat = m_->geom_matid[g];
        const float* mc = mat >= 0 ? m_->mat_rgba + 4 * mat : c;
        r.rgba = {mc[0], mc[1], mc[2], 1.0f};
      }
      rotors_.push_back(r);
    }
  }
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
  framed_ = false;

  // size and mass of the tracked vehicle: its subtree's geoms (visual ones included)
  vehicle_radius_ = 0.5;
  vehicle_mass_ = 1.0;
  if (track > 0) {
    double radius = 0.0;
    for (int g = 0; g < m_->ngeom; ++g) {
      if (!InSubtree(m_, m_->geom_bodyid[g], track)) continue;
      // geom centre in the tracked body's frame is not stored for descendants: bound it by
      // the chain of body offsets (exact for geoms of the body itself)
      double offset = Eigen::Vector3d(m_->geom_pos + 3 * g).norm();
      for (int b = m_->geom_bodyid[g]; b != track && b > 0; b = m_->body_parentid[b]) {
        offset += Eigen::Vector3d(m_->body_pos + 3 * b).norm();
      }
      radius = std::max(radius, offset + m_->geom_rbound[g]);
    }
    if (radius > 0) vehicle_radius_ = radius;
    if (m_->body_subtreemass[track] > 0) vehicle_mass_ = m_->body_subtreemass[track];
  }

  mjv_defaultCamera(&cam_);
  const bool model_camera = camera.name != "chase" && camera.name != "fixed" &&
                            camera.name != "top" && !camera.name.empty();
  const int camid = model_camera ? mj_name2id(m_, mjOBJ_CAMERA, camera.name.c_str()) : -1;
  if (camid >= 0) {
    preset_ = Preset::kModel;
    cam_.type = mjCAMERA_FIXED;
    cam_.fixedcamid = camid;
    return;
  }
  // Free cameras whose look-at point we set at every frame (rather than mjCAMERA_TRACKING,
  // whose smoothing depends on how often frames are rendered).
  preset_ = camera.name == "fixed" ? Preset::kFixed
            : camera.name == "top" ? Preset::kTop
                                   : Preset::kChase;
  cam_.type = mjCAMERA_FREE;
  cam_.azimuth = camera.azimuth_deg;
  cam_.elevation = camera.elevation_deg;
  if (preset_ == Preset::kTop) {
    cam_.azimuth = 90.0;  // image up = world +y, right = world +x
    cam_.elevation = -90.0;
  }
  const double tan_half = std::tan(0.5 * m_->vis.global.fovy * kDeg);
  // the vehicle's diameter spans half the image height
  cam_.distance = camera.distance_m > 0 ? camera.distance_m
                                        : vehicle_radius_ / (0.5 * tan_half);
}

void Renderer::SetPaths(const std::vector<Eigen::Vector3d>& desired_W,
                        const std::vector<Eigen::Vector3d>& flown_W) {
  desired_W_ = desired_W;
  flown_W_ = flown_W;
}

void Renderer::FrameScene(const mjData* d) {
  // points to keep in view: both paths and the vehicle, each grown by the vehicle radius
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : desired_W_) if (p.allFinite()) pts.push_back(p);
  for (const auto& p : flown_W_) if (p.allFinite()) pts.push_back(p);
  if (track_body_ >= 0) pts.emplace_back(d->xpos[3 * track_body_], d->xpos[3 * track_body_ + 1],
                                         d->xpos[3 * track_body_ + 2]);
  if (pts.empty()) pts.emplace_back(0, 0, 0);
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double r = vehicle_radius_;
  lo.array() -= r;
  hi.array() += r;
  lo.z() = std::max(lo.z(), 0.0);  // nothing below the floor needs to be seen
  const Eigen::Vector3d center = 0.5 * (lo + hi);

  Eigen::Vector3d fwd, up, right;
  FreeCameraAxes(cam_.azimuth, cam_.elevation, &fwd, &up, &right);
  const double ty = std::tan(0.5 * m_->vis.global.fovy * kDeg) * (1.0 - camera_.margin);
  const double tx = ty * static_cast<double>(width_) / height_;
  // distance from the centre such that every bounding-box corner projects inside the frame:
  // for corner offset q, |q.right| <= tx (dist - q.fwd) and |q.up| <= ty (dist - q.fwd)
  double dist = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                            (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d q = p - center;
    dist = std::max(dist, q.dot(fwd) + std::abs(q.dot(right)) / tx);
    dist = std::max(dist, q.dot(fwd) + std::abs(q.dot(up)) / ty);
  }
  for (int i = 0; i < 3; ++i) cam_.lookat[i] = center[i];
  cam_.distance = std::max(dist, 2.0 * r);
  framed_ = true;
}

void Renderer::UpdateCamera(const mjData* d) {
  if (preset_ == Preset::kModel) return;
  if (preset_ == Preset::kFixed || preset_ == Preset::kTop) {
    if (!framed_) FrameScene(d);
    return;
  }
  Eigen::Vector3d lookat = camera_.lookat_offset_W;
  if (track_body_ >= 0) {
    lookat += Eigen::Vector3d(d->xpos[3 * track_body_], d->xpos[3 * track_body_ + 1],
                              d->xpos[3 * track_body_ + 2]);
  }
  for (int i = 0; i < 3; ++i) cam_.lookat[i] = lookat[i];
}

mjvGeom* Renderer::NewGeom(int type, const std::array<float, 4>& rgba) {
  if (scn_.ngeom >= scn_.maxgeom) return nullptr;
  mjvGeom* g = scn_.geoms + scn_.ngeom;
  mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba.data());
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  ++scn_.ngeom;
  return g;
}

void Renderer::AddRotors(const mjData* d) {
  const double t = d->time;
  const double dt = t > last_time_ ? t - last_time_ : 0.0;
  last_time_ = t;
  if (rotors_.empty()) return;
  const double g = std::abs(m_->opt.gravity[2]) > 0 ? std::abs(m_->opt.gravity[2]) : 9.81;
  const double hover_thrust = vehicle_mass_ * g / static_cast<double>(rotors_.size());
  for (Rotor& r : rotors_) {
    const Eigen::Vector3d p(d->site_xpos + 3 * r.site);
    Eigen::Matrix3d R;  // site frame in world, columns = site axes
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = d->site_xmat[9 * r.site + 3 * i + j];
    const Eigen::Vector3d ex = R.col(0), ey = R.col(1), ez = R.col(2);
    // propeller: visual speed ~ sqrt(thrust) like the real rotor speed
    const double thrust = std::max(0.0, static_cast<double>(d->actuator_force[r.actuator]));
    const double rate = 2.0 * kPi * options_.prop_rev_per_s *
                        std::sqrt(hover_thrust > 0 ? thrust / hover_thrust : 0.0);
    r.angle = std::fmod(r.angle + (r.spin != 0 ? r.spin : 1.0) * rate * dt, 2.0 * kPi);
    const Eigen::Vector3d hub = p + ez * (r.height + 0.004);
    const Eigen::Vector3d blade =
        (std::cos(r.angle) * ex + std::sin(r.angle) * ey) * (0.95 * r.radius);
    if (mjvGeom* gb = NewGeom(mjGEOM_BOX, {{0.08f, 0.08f, 0.09f, 1.0f}})) {
      // a flat box along the blade (cheaper than a capsule): axes blade, ez x blade, ez
      const Eigen::Vector3d u = blade.normalized(), v = ez.cross(u);
      const double half_w = 0.09 * r.radius;  // relative: a micro rotor gets a thin blade too
      const mjtNum size[3] = {0.95 * r.radius, half_w, 0.3 * half_w};
      const mjtNum pos[3] = {hub.x(), hub.y(), hub.z()};
      const mjtNum mat[9] = {u.x(), v.x(), ez.x(), u.y(), v.y(), ez.y(), u.z(), v.z(), ez.z()};
      mjv_initGeom(gb, mjGEOM_BOX, size, pos, mat, gb->rgba);
      gb->category = mjCAT_DECOR;
      gb->objtype = mjOBJ_UNKNOWN;
      gb->objid = -1;
    }
    if (r.spin == 0) continue;
    // curved arrow: 240 degrees of arc around the rotor, head in the spin direction; it starts
    // on the outer side (away from the vehicle centre) so the arms do not hide it
    const double arc_r = 1.2 * r.radius;
    const double z_lift = r.height + 0.012;
    Eigen::Vector3d out = p;
    if (track_body_ >= 0) out -= Eigen::Vector3d(d->xpos + 3 * track_body_);
    const double phi0 = std::atan2(out.dot(ey), out.dot(ex)) - r.spin * 100.0 * kDeg;
    const int nseg = 9;
    const double span = 200.0 * kDeg;
    const double width = 0.06 * r.radius;
    auto arc_point = [&](double phi) {
      return Eigen::Vector3d(p + ez * z_lift +
                             arc_r * (std::cos(phi) * ex + std::sin(phi) * ey));
    };
    for (int k = 0; k < nseg; ++k) {
      const Eigen::Vector3d a = arc_point(phi0 + r.spin * span * k / nseg);
      const Eigen::Vector3d b = arc_point(phi0 + r.spin * span * (k + 1) / nseg);
      // unlit lines: a capsule costs hundreds of triangles in the software renderer
      if (mjvGeom* ga = NewGeom(mjGEOM_LINE, r.rgba)) {
        mjv_makeConnector(ga, mjGEOM_LINE, 1.5 * line_width_, a.x(), a.y(), a.z(), b.x(), b.y(),
                          b.z());
        ga->emission = 1.0f;
      }
    }
    // arrow head: tangent at the end of the arc
    const double phi_end = phi0 + r.spin * span;
    const Eigen::Vector3d tip = arc_point(phi_end);
    const Eigen::Vector3d tangent =
        r.spin * (-std::sin(phi_end) * ex + std::cos(phi_end) * ey);
    const Eigen::Vector3d tail = tip - tangent * (0.5 * r.radius);
    const Eigen::Vector3d head = tip + tangent * (0.25 * r.radius);
    if (mjvGeom* gh = NewGeom(mjGEOM_ARROW, r.rgba)) {
      mjv_makeConnector(gh, mjGEOM_ARROW, 3.0 * width, tail.x(), tail.y(), tail.z(), head.x(),
                        head.y(), head.z());
      gh->emission = 0.4f;
    }
  }
}

void Renderer::AddPath(const std::vector<Eigen::Vector3d>& path_W,
                       const std::array<float, 4>& rgba, double rail_px, double lift_m) {
  const int npoints = static_cast<int>(path_W.size());
  if (npoints < 1 || options_.max_path_segments == 0) return;
  const bool line = options_.path_style == PathStyle::kLine;
  const int type = line ? mjGEOM_LINE : mjGEOM_CAPSULE;
  const double width = line ? line_width_ : options_.capsule_radius_m;
  // size of a pixel at unit distance from the camera [m/m]
  const double px_per_m = scn_.camera[0].frustum_near > 0
                              ? 2.0 * scn_.camera[0].frustum_top / scn_.camera[0].frustum_near /
                                    static_cast<double>(height_)
                              : 0.0;
  // the camera position of the scene (both eyes are the same without stereo)
  const Eigen::Vector3d eye(scn_.camera[0].pos[0], scn_.camera[0].pos[1], scn_.camera[0].pos[2]);
  auto lift = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    const Eigen::Vector3d to_eye = eye - p;
    const double n = to_eye.norm();
    return n > 2.0 * lift_m && lift_m > 0 ? Eigen::Vector3d(p + to_eye * (lift_m / n)) : p;
  };
  // a path that stays at one point (a set point) is drawn as a target: a sphere and a drop
  // line to the floor
  bool point = path_W[0].allFinite();
  for (int i = 1; i < npoints && point; ++i) {
    point = (path_W[i] - path_W[0]).squaredNorm() < 1e-12;
  }
  if (point) {
    const Eigen::Vector3d& p = path_W[0];
    std::array<float, 4> translucent = rgba;
    translucent[3] = 0.6f;
    if (mjvGeom* g = NewGeom(mjGEOM_SPHERE, translucent)) {
      const mjtNum size[3] = {0.12 * vehicle_radius_, 0, 0};
      const mjtNum pos[3] = {p.x(), p.y(), p.z()};
      mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, translucent.data());
      g->category = mjCAT_DECOR;
      g->objtype = mjOBJ_UNKNOWN;
      g->objid = -1;
      g->emission = 0.3f;
    }
    if (p.z() > 0.0) {
      if (mjvGeom* g = NewGeom(type, rgba)) {
        mjv_makeConnector(g, type, width, p.x(), p.y(), 0.0, p.x(), p.y(), p.z());
        g->emission = 0.3f;
      }
    }
    return;
  }
  // decimate evenly: at most max_path_segments segments, first and last points kept
  const int nseg = std::min(npoints - 1, options_.max_path_segments);
  int prev = 0;
  for (int s = 1; s <= nseg; ++s) {
    const int next = static_cast<int>((static_cast<long long>(s) * (npoints - 1)) / nseg);
    const Eigen::Vector3d a = lift(path_W[prev]);
    const Eigen::Vector3d b = lift(path_W[next]);
    prev = next;
    if (!a.allFinite() || !b.allFinite()) continue;
    // a zero-length connector has no direction: skip it
    if ((b - a).squaredNorm() < 1e-18) continue;
    if (rail_px > 0 && line) {
      // two lines beside the segment, rail_px pixels either side across the view direction
      Eigen::Vector3d n = (b - a).cross(eye - a);
      if (n.squaredNorm() < 1e-18) continue;  // seen end-on
      n.normalize();
      for (double side : {-1.0, 1.0}) {
        const Eigen::Vector3d oa = a + n * (side * rail_px * px_per_m * (eye - a).norm());
        const Eigen::Vector3d ob = b + n * (side * rail_px * px_per_m * (eye - b).norm());
        mjvGeom* g = NewGeom(type, rgba);
        if (g == nullptr) return;
        mjv_makeConnector(g, type, width, oa.x(), oa.y(), oa.z(), ob.x(), ob.y(), ob.z());
        g->emission = 0.3f;
      }
      continue;
    }
    mjvGeom* g = NewGeom(type, rgba);
    if (g == nullptr) return;
    mjv_makeConnector(g, type, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
    g->emission = 0.3f;
  }
}

const std::vector<uint8_t>& Renderer::Render(mjData* d, const std::vector<std::string>& hud_left,
                                             const std::vector<std::string>& hud_right) {
  if (d == nullptr) throw std::invalid_argument("Renderer::Render: null mjData");
  MakeCurrent();
  UpdateCamera(d);
  mjv_updateScene(m_, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  AddPath(desired_W_, options_.desired_rgba, 2.5 * height_ / 480.0, 0.0);
  AddPath(flown_W_, options_.flown_rgba, 1.0, 0.02);
  if (options_.rotor_decor) AddRotors(d);
  if (!shadows_ && track_body_ > 0) {
    // blob shadow: a dark translucent disc on the floor under the vehicle, fainter with height
    const double* p = d->xpos + 3 * track_body_;
    const float alpha = static_cast<float>(0.45 / (1.0 + 0.15 * std::max(0.0, p[2])));
    if (mjvGeom* g = NewGeom(mjGEOM_CYLINDER, {{0.0f, 0.0f, 0.0f, alpha}})) {
      const mjtNum size[3] = {0.75 * vehicle_radius_, 0.001, 0};
      const mjtNum pos[3] = {p[0], p[1], 0.002};
      mjv_initGeom(g, mjGEOM_CYLINDER, size, pos, nullptr, g->rgba);
      g->category = mjCAT_DECOR;
      g->objtype = mjOBJ_UNKNOWN;
      g->objid = -1;
    }
  }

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
    const int fd = ::open(tmp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
      message = "cannot open " + tmp_path + " for writing: " + WriteFailureText(errno);
      break;
    }
    int err = WriteAllBytes(fd, reinterpret_cast<const char*>(pkt->data),
                            static_cast<std::size_t>(pkt->size));
    if (::close(fd) != 0 && err == 0) err = errno;
    if (err != 0) {
      std::remove(tmp_path.c_str());
      message = "cannot write: " + WriteFailureText(err);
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
