// Headless off-screen rendering of a MuJoCo scene: an OSMesa (software OpenGL) context, MuJoCo's
// abstract scene and OpenGL renderer, the desired and flown paths drawn as extra geoms, and a
// text HUD. Produces RGB24 frames (top row first) for the video writer and PNG stills.
//
// Depends only on MuJoCo, OSMesa, libav* and Eigen: no quadsim controller or plugin code, so any
// app can call it with an mjModel/mjData.
//
// Threading: one Renderer per thread. Each Renderer owns its own OSMesa context and makes it
// current at the start of every call that uses OpenGL, so several Renderers may live in one
// thread (used in turn) or in different threads (used at the same time).
#ifndef QUADSIM_APPS_RENDER_RENDERER_H_
#define QUADSIM_APPS_RENDER_RENDERER_H_

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

namespace quadsim {

// Where the camera looks from. Three presets are computed by the renderer (they ignore model
// cameras of the same name, whose framing cannot know the trajectory):
//  - "chase": follows `track_body` from a fixed world direction (azimuth/elevation), at a
//    distance that makes the vehicle span half the image height (or `distance_m`);
//  - "fixed": a still camera looking from azimuth/elevation at the whole scene: the desired path,
//    the flown trail so far and the vehicle at the first frame, with `margin` to spare;
//  - "top": straight down (world +x to the right, +y up in the image), framing the same scene.
// Any other name selects the model camera of that name (mode, pose, fovy from the MJCF); a name
// the model does not have falls back to "chase".
struct CameraSpec {
  std::string name = "chase";
  // Body the camera follows/frames (its world position xpos). Empty: the first body that has a
  // free joint, else the world origin.
  std::string track_body;
  double distance_m = 0.0;       // chase: distance from the body [m]; <= 0: auto from its size
  double azimuth_deg = 120.0;    // chase/fixed: view direction about world +z, 0 looks along +x
  double elevation_deg = -25.0;  // chase/fixed: negative looks down [deg]
  double margin = 0.12;          // fixed/top: fraction of the half image kept free at the edges
  // Added to the tracked point [m, world frame] (e.g. look slightly above the body).
  Eigen::Vector3d lookat_offset_W = Eigen::Vector3d::Zero();
};

// How a path (desired trajectory, flown trail) is drawn.
enum class PathStyle {
  kLine,     // unlit GL lines, `line_width_px` wide: cheapest in software rendering
  kCapsule,  // thin lit capsules of radius `capsule_radius_m`: nicer, slower
};

// Fixed at construction: quality/speed trade-offs of the software renderer.
struct RenderOptions {
  // Shadow mapping: MuJoCo renders the scene once more per shadow-casting light, which about
  // doubles the software renderer's cost. kAuto: on up to 640x480 (0.31 Mpx), off above, where
  // a soft blob under the vehicle stands in (as it does whenever shadows are off).
  enum class Shadows { kOff, kOn, kAuto };
  Shadows shadows = Shadows::kAuto;
  bool reflection = false;   // reflective floor (costs one extra scene pass)
  bool skybox = true;        // skybox texture, if the model has one
  int shadow_size = 1024;    // shadow map size [px] (m->vis.quality.shadowsize)
  int multisamples = 0;      // MSAA samples of the off-screen buffer (0: none, fastest)
  // Tessellation of spheres, capsules and cylinders (m->vis.quality.numslices/numstacks); the
  // software renderer pays per triangle. 0: keep the model's values.
  int slices = 16;
  int stacks = 8;
  // mjtFontScale for the HUD text; 0: by image height (100 up to 540 px, 150 up to 900, 200).
  int font_scale = 0;
  // Budget of extra scene geoms for each path [segments]. Longer paths are decimated evenly to
  // fit (the first and last points are always kept).
  int max_path_segments = 300;
  PathStyle path_style = PathStyle::kLine;
  // kLine: width [px] of the spin-direction arcs' and paths' lines as passed to MuJoCo; 0: by
  // image height (2 px per 480 px). (MuJoCo 2.2.2's renderer draws lines at its own fixed
  // width, so the desired path is drawn as a band of two lines beside the flown trail.)
  double line_width_px = 0.0;
  double capsule_radius_m = 0.01;    // kCapsule radius [m]
  std::array<float, 4> desired_rgba{{0.10f, 0.45f, 1.00f, 1.0f}};  // desired trajectory: blue
  std::array<float, 4> flown_rgba{{1.00f, 0.35f, 0.10f, 1.0f}};    // flown trail: orange
  // Rotor decorations on every site-transmission actuator: a two-blade propeller turning in the
  // rotor's spin direction (at a visual rate, `prop_rev_per_s` at hover thrust, scaled by
  // sqrt(thrust / hover thrust) so a stopped rotor stops) and a curved arrow showing that
  // direction in still frames. Spin direction: clockwise about the site's +z axis when the
  // actuator's yaw gear (gear[5]) is positive (a yaw reaction +K_D Omega^2 on the airframe means
  // the propeller turns the other way), counter-clockwise when it is negative (docs/physics.md).
  bool rotor_decor = true;
  double prop_rev_per_s = 1.5;
};

// Off-screen renderer for one model. Not copyable.
class Renderer {
 public:
  // Creates the OSMesa context and MuJoCo's scene and GL context for `m` at width x height [px].
  // The renderer keeps its own copy of `m` (taken now; later edits of `m` are not seen) with the
  // off-screen buffer size set to width x height, so the caller need not touch m->vis.
  // Throws std::invalid_argument for a non-positive size and std::runtime_error when the OSMesa
  // context or MuJoCo's GL context cannot be created.
  Renderer(const mjModel* m, int width, int height, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Selects the camera for the following frames. Throws std::invalid_argument when
  // `track_body` names a body that does not exist.
  void SetCamera(const CameraSpec& camera);
  const CameraSpec& camera() const { return camera_; }

  // Sets the polylines drawn in the following frames [m, world frame]: the desired trajectory
  // and the flown trail. Either may be empty. Copies the points.
  void SetPaths(const std::vector<Eigen::Vector3d>& desired_W,
                const std::vector<Eigen::Vector3d>& flown_W);

  // Renders the state in `d` (made for the model given at construction) with the HUD text:
  // `hud_left` lines in the top-left corner, `hud_right` lines in the top-right corner. A line
  // that contains a tab is drawn as two columns, "label\tvalue". Returns the frame: RGB24,
  // width*height*3 bytes, top row first; the reference stays valid until the next Render.
  // `d` is not changed in any way visible to the simulation, but MuJoCo's mjv_updateScene takes
  // a non-const mjData, so the caller must not step `d` in another thread meanwhile.
  const std::vector<uint8_t>& Render(mjData* d, const std::vector<std::string>& hud_left = {},
                                     const std::vector<std::string>& hud_right = {});

  // The last rendered frame (RGB24, top row first; zeros before the first Render).
  const std::vector<uint8_t>& frame() const { return rgb_; }

  // Writes the last rendered frame as a PNG (via a temporary file renamed on success). Returns
  // false, with the reason in *error when given, on failure.
  bool WritePng(const std::string& path, std::string* error = nullptr) const;

  int width() const { return width_; }
  int height() const { return height_; }
  // OpenGL renderer string of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& gl_renderer() const { return gl_renderer_; }
  bool shadows() const { return shadows_; }

 private:
  void MakeCurrent() const;
  // `rail_px` > 0 draws the path as two lines that far [px] either side of it (a wide band:
  // MuJoCo draws every line at one fixed width); `lift_m` moves every point that far towards
  // the camera so that a path drawn over another (the flown trail over the desired path) wins
  // the depth test instead of z-fighting with it.
  void AddPath(const std::vector<Eigen::Vector3d>& path_W, const std::array<float, 4>& rgba,
               double rail_px, double lift_m);
  void AddRotors(const mjData* d);
  void UpdateCamera(const mjData* d);
  void FrameScene(const mjData* d);  // fixed/top: fit the scene once
  mjvGeom* NewGeom(int type, const std::array<float, 4>& rgba);  // nullptr when full

  int width_ = 0, height_ = 0;
  RenderOptions options_;
  CameraSpec camera_;
  mjModel* m_ = nullptr;            // own copy
  void* osmesa_ = nullptr;          // OSMesaContext
  std::vector<uint8_t> osmesa_buffer_;  // OSMesa's window buffer (unused for drawing)
  mjvScene scn_;
  mjvOption opt_;
  mjvCamera cam_;
  mjrContext con_;
  int track_body_ = -1;             // free camera target body, -1: world origin
  enum class Preset { kChase, kFixed, kTop, kModel } preset_ = Preset::kChase;
  bool framed_ = false;             // fixed/top: framing computed
  double vehicle_radius_ = 0.5;     // [m] bounding radius of the tracked body's subtree geoms
  double vehicle_mass_ = 1.0;       // [kg] subtree mass of the tracked body
  double line_width_ = 2.0;         // [px]
  bool shadows_ = true;             // shadow mapping on
  struct Rotor {
    int actuator = -1, site = -1;
    double spin = 0.0;          // +1 ccw about site +z, -1 cw, 0 unknown
    double radius = 0.1;        // [m]
    double height = 0.03;       // [m] above the site along its z axis
    std::array<float, 4> rgba{{1, 1, 1, 1}};
    double angle = 0.0;         // [rad] visual propeller angle
  };
  std::vector<Rotor> rotors_;
  double last_time_ = 0.0;          // sim time of the previous Render (propeller animation)
  std::vector<Eigen::Vector3d> desired_W_, flown_W_;
  std::vector<uint8_t> rgb_, rgb_bottom_up_;
  std::string gl_renderer_;
};

// Encodes an RGB24 image (top row first, width*height*3 bytes) as PNG at `path` (temporary file,
// renamed on success). Returns false, with the reason in *error when given, on failure.
bool WritePngRgb24(const std::string& path, const uint8_t* rgb, int width, int height,
                   std::string* error = nullptr);

}  // namespace quadsim

#endif  // QUADSIM_APPS_RENDER_RENDERER_H_
