// Video and rendering tests (issue 4 §7): a short scenario renders an H.264 MP4 that ffprobe reads
// with the expected codec, pixel format, size, frame rate, frame count and duration, and a
// last-frame PNG of the expected size; the quadrotor is visible where the camera puts it; the
// image is the right way up; VideoWriter leaves no file when a video is not finished.
//
// ffprobe comes from Debian's ffmpeg package (scripts/setup.sh installs it). It is an independent
// decoder: what it reads is what a browser or player gets.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "apps/render/renderer.h"
#include "apps/render/video.h"
#include "apps/run/runner.h"
#include "apps/io/scenario.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder for one test.
fs::path TempDir(const std::string& name) {
  fs::path dir = fs::path(testing::TempDir()) /
                 ("quadsim_render_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Runs a command and returns its standard output; *status gets the exit status.
std::string Capture(const std::string& command, int* status) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) {
    *status = -1;
    return out;
  }
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  *status = pclose(p);
  return out;
}

// "key=value" lines of ffprobe's default writer (nw=1) as a map; repeated keys keep the last.
std::map<std::string, std::string> ParseKeyValues(const std::string& text) {
  std::map<std::string, std::string> kv;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

std::map<std::string, std::string> Probe(const fs::path& file, const std::string& entries,
                                         bool count_frames) {
  int status = 0;
  const std::string cmd = std::string("ffprobe -v error ") +
                          (count_frames ? "-count_frames " : "") +
                          "-select_streams v:0 -show_entries " + entries +
                          " -of default=nw=1 '" + file.string() + "' 2>&1";
  const std::string out = Capture(cmd, &status);
  EXPECT_EQ(status, 0) << "ffprobe failed (is Debian's ffmpeg installed? scripts/setup.sh):\n"
                       << cmd << "\n" << out;
  return ParseKeyValues(out);
}

Scenario ShortScenario(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"duration=1.5", "video.enabled=true", "video.width=320",
                                   "video.height=240", "video.fps=20", "video.camera=chase"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return LoadScenario(ScenarioDir() + "/setpoint.yaml", sets);
}

// The run's MP4 is H.264/yuv420p at the scenario's size and rate with exactly duration x fps
// frames (no frame lost or duplicated), each 1/fps apart, and the last-frame PNG has the size.
TEST(RenderVideo, ShortScenarioMp4HasExpectedStreamFramesAndPng) {
  const fs::path dir = TempDir("mp4");
  const Scenario s = ShortScenario();
  RunOptions o;
  o.video_path = (dir / "video.mp4").string();
  o.last_frame_path = (dir / "last_frame.png").string();
  const RunResult r = RunScenario(s, o);
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  // 1.5 s at 20 frames/s: frames at t = 0, 0.05, ..., 1.45 s
  const int expected_frames = 30;
  EXPECT_EQ(r.frames, expected_frames);
  ASSERT_TRUE(fs::exists(dir / "video.mp4"));
  EXPECT_FALSE(fs::exists(dir / "video.mp4.tmp"));
  EXPECT_FALSE(fs::exists(dir / "last_frame.png.tmp"));

  auto st = Probe(dir / "video.mp4",
                  "stream=codec_name,pix_fmt,width,height,r_frame_rate,avg_frame_rate,"
                  "nb_read_frames:format=duration,format_name",
                  /*count_frames=*/true);
  EXPECT_EQ(st["codec_name"], "h264");
  EXPECT_EQ(st["pix_fmt"], "yuv420p");
  EXPECT_EQ(st["width"], "320");
  EXPECT_EQ(st["height"], "240");
  EXPECT_EQ(st["r_frame_rate"], "20/1");
  EXPECT_EQ(st["avg_frame_rate"], "20/1");
  EXPECT_EQ(st["nb_read_frames"], std::to_string(expected_frames));
  EXPECT_NE(st["format_name"].find("mp4"), std::string::npos) << st["format_name"];
  // duration = frames / fps; ffprobe prints microseconds, the MP4 stores 1/fps ticks exactly
  EXPECT_NEAR(std::stod(st["duration"]), 1.5, 1e-6);

  // every decoded frame is 1/fps after the previous one (no duplicate or missing timestamps);
  // ffprobe prints pts_time with 6 decimals: tolerance 2e-6 s
  int status = 0;
  const std::string times =
      Capture("ffprobe -v error -select_streams v:0 -show_entries frame=pts_time -of csv=p=0 '" +
                  (dir / "video.mp4").string() + "'",
              &status);
  ASSERT_EQ(status, 0);
  std::istringstream in(times);
  std::vector<double> pts;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) pts.push_back(std::stod(line));
  }
  ASSERT_EQ(pts.size(), static_cast<size_t>(expected_frames));
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR(pts[i], i / 20.0, 2e-6) << "frame " << i;

  // faststart: the moov atom comes before the mdat atom
  FILE* f = std::fopen((dir / "video.mp4").c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::vector<char> head(4096);
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::fclose(f);
  const std::string h(head.begin(), head.end());
  const size_t moov = h.find("moov"), mdat = h.find("mdat");
  ASSERT_NE(moov, std::string::npos) << "moov atom not in the first 4 KiB: no faststart";
  EXPECT_TRUE(mdat == std::string::npos || moov < mdat);

  auto png = Probe(dir / "last_frame.png", "stream=codec_name,width,height", false);
  EXPECT_EQ(png["codec_name"], "png");
  EXPECT_EQ(png["width"], "320");
  EXPECT_EQ(png["height"], "240");
  fs::remove_all(dir);
}

// A flight without video writes no MP4.
TEST(RenderVideo, DisabledVideoWritesNothing) {
  const fs::path dir = TempDir("novideo");
  const Scenario s = ShortScenario({"video.enabled=false", "duration=0.2"});
  RunOptions o;
  o.video_path = (dir / "video.mp4").string();
  o.last_frame_path = (dir / "last_frame.png").string();
  const RunResult r = RunScenario(s, o);
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  EXPECT_EQ(r.frames, 0);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

// ---- the renderer on the shipped model, with and without the vehicle ----

class RenderScene : public testing::Test {
 protected:
  void SetUp() override {
    char err[1000] = "";
    m_ = mj_loadXML(DefaultModelPath().c_str(), nullptr, err, sizeof err);
    ASSERT_NE(m_, nullptr) << err;
    // the same model with the vehicle's geoms transparent (alpha 0, no material): what the
    // camera sees without the vehicle; bounding radii (used for framing) are unchanged
    hidden_ = mj_copyModel(nullptr, m_);
    body_ = mj_name2id(m_, mjOBJ_BODY, "quadrotor");
    ASSERT_GT(body_, 0);
    for (int g = 0; g < hidden_->ngeom; ++g) {
      if (hidden_->geom_bodyid[g] != body_) continue;
      hidden_->geom_matid[g] = -1;
      hidden_->geom_rgba[4 * g + 3] = 0.0f;
    }
    d_ = mj_makeData(m_);
    dh_ = mj_makeData(hidden_);
  }
  void TearDown() override {
    if (d_) mj_deleteData(d_);
    if (dh_) mj_deleteData(dh_);
    if (hidden_) mj_deleteModel(hidden_);
    if (m_) mj_deleteModel(m_);
  }
  // Puts the vehicle at p with yaw psi (rad) in both mjData and computes positions.
  void Place(const Eigen::Vector3d& p, double psi) {
    for (mjData* d : {d_, dh_}) {
      const int adr = m_->jnt_qposadr[m_->body_jntadr[body_]];
      for (int i = 0; i < 3; ++i) d->qpos[adr + i] = p[i];
      d->qpos[adr + 3] = std::cos(psi / 2);
      d->qpos[adr + 4] = 0;
      d->qpos[adr + 5] = 0;
      d->qpos[adr + 6] = std::sin(psi / 2);
      d->time = 1.0;
    }
    mj_kinematics(m_, d_);
    mj_kinematics(hidden_, dh_);
  }

  mjModel* m_ = nullptr;
  mjModel* hidden_ = nullptr;
  mjData* d_ = nullptr;
  mjData* dh_ = nullptr;
  int body_ = -1;
};

struct Diff {
  double fraction = 0;        // changed pixels / all pixels
  double cx = 0, cy = 0;      // centroid of the changed pixels [px]
  double corner_fraction = 0; // changed pixels in the four corner patches / their pixels
};

// Pixels whose RGB differs by more than 40 (of 3 x 255) count as changed: well above the
// rounding noise of two renders of the same scene (which are bit-identical here) and below the
// contrast of the dark frame and coloured rotors against floor or sky.
Diff Compare(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int w, int h) {
  Diff r;
  long n = 0, corner_n = 0, corner_total = 0;
  double sx = 0, sy = 0;
  const int cw = w / 8, ch = h / 8;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = (static_cast<size_t>(y) * w + x) * 3;
      const int d = std::abs(a[i] - b[i]) + std::abs(a[i + 1] - b[i + 1]) +
                    std::abs(a[i + 2] - b[i + 2]);
      const bool changed = d > 40;
      const bool corner = (x < cw || x >= w - cw) && (y < ch || y >= h - ch);
      if (corner) {
        ++corner_total;
        corner_n += changed;
      }
      if (!changed) continue;
      ++n;
      sx += x;
      sy += y;
    }
  }
  r.fraction = static_cast<double>(n) / (static_cast<double>(w) * h);
  if (n > 0) {
    r.cx = sx / n;
    r.cy = sy / n;
  }
  r.corner_fraction = corner_total ? static_cast<double>(corner_n) / corner_total : 0;
  return r;
}

// Each camera preset puts the quadrotor in the middle of the image (chase follows it; fixed and
// top frame the scene, here the vehicle alone) and it covers a good part of the frame.
TEST_F(RenderScene, QuadrotorVisibleWhereTheCameraPutsIt) {
  constexpr int kW = 320, kH = 240;
  RenderOptions with;
  // a cast shadow would also differ between the renders: keep only the body (the blob shadow
  // that replaces it is drawn in both)
  with.shadows = RenderOptions::Shadows::kOff;
  RenderOptions without = with;
  without.rotor_decor = false;  // propellers and spin arrows belong to the vehicle
  for (const std::string cam : {"chase", "fixed", "top"}) {
    SCOPED_TRACE(cam);
    Place(Eigen::Vector3d(1.0, -0.5, 2.0), 0.3);
    Renderer a(m_, kW, kH, with), b(hidden_, kW, kH, without);
    CameraSpec spec;
    spec.name = cam;
    a.SetCamera(spec);
    b.SetCamera(spec);
    const std::vector<uint8_t> fa = a.Render(d_, {"time\t1.00 s"});
    const std::vector<uint8_t> fb = b.Render(dh_, {"time\t1.00 s"});
    ASSERT_EQ(fa.size(), static_cast<size_t>(kW * kH * 3));
    const Diff df = Compare(fa, fb, kW, kH);
    // The frame (hub, four 1 m arms, rotors) spans about 40 % of the image height in chase and
    // most of it in fixed/top; thin arms seen at a slant cover much less area than their span:
    // at least 0.5 % of the pixels must change (a "speck" of 10x10 px would be 0.13 %).
    EXPECT_GT(df.fraction, 0.005);
    // ... and no more than 60 %: the rest of the scene is the same
    EXPECT_LT(df.fraction, 0.6);
    // the changed pixels are centred on the image centre (within 12 % of the size: the
    // body's visual centre is not exactly its origin, e.g. the front marker)
    EXPECT_NEAR(df.cx, kW / 2.0, 0.12 * kW);
    EXPECT_NEAR(df.cy, kH / 2.0, 0.12 * kH);
    // the corners show the same background in both (the HUD is in the top left corner and the
    // same in both renders)
    EXPECT_LT(df.corner_fraction, 0.01);
  }
}

// The top view has world +x to the right and +y up: with zero yaw, rotor 1 (+x, orange) is right
// of rotor 2 (-y, cyan) ... and the chase/fixed views have sky above floor (not upside down).
TEST_F(RenderScene, ImagesAreTheRightWayUp) {
  constexpr int kW = 320, kH = 240;
  RenderOptions opt;
  opt.shadows = RenderOptions::Shadows::kOff;
  Place(Eigen::Vector3d(0, 0, 2.0), 0.0);
  {
    Renderer r(m_, kW, kH, opt);
    CameraSpec spec;
    spec.name = "top";
    r.SetCamera(spec);
    const std::vector<uint8_t>& f = r.Render(d_);
    // the red front marker sits at body +x: find strongly red pixels
    double sx = 0, sy = 0;
    long n = 0;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const uint8_t* p = &f[(static_cast<size_t>(y) * kW + x) * 3];
        if (p[0] > 150 && p[1] < 80 && p[2] < 80) {
          sx += x;
          sy += y;
          ++n;
        }
      }
    }
    ASSERT_GT(n, 0) << "no red front marker in the top view";
    // right of centre by more than 2 % of the width, and at the centre's height within 8 %
    EXPECT_GT(sx / n, kW / 2.0 + 0.02 * kW);
    EXPECT_NEAR(sy / n, kH / 2.0, 0.08 * kH);
  }
  for (const std::string cam : {"chase", "fixed"}) {
    SCOPED_TRACE(cam);
    Renderer r(m_, kW, kH, opt);
    CameraSpec spec;
    spec.name = cam;
    spec.elevation_deg = -10;  // a shallow look so that both the sky and the floor are in view
    r.SetCamera(spec);
    const std::vector<uint8_t>& f = r.Render(d_);
    // the top-middle pixel is sky (blue dominant, from the gradient skybox); the bottom-middle
    // pixel is floor (grey checker: blue not above red + 40)
    const uint8_t* top = &f[(static_cast<size_t>(2) * kW + kW / 2) * 3];
    const uint8_t* bottom = &f[(static_cast<size_t>(kH - 3) * kW + kW / 2) * 3];
    EXPECT_GT(top[2], top[0] + 40) << int(top[0]) << "," << int(top[1]) << "," << int(top[2]);
    EXPECT_LT(bottom[2], bottom[0] + 40)
        << int(bottom[0]) << "," << int(bottom[1]) << "," << int(bottom[2]);
  }
}

// WritePng writes a PNG of the renderer's size, atomically.
TEST_F(RenderScene, PngHasTheFrameSize) {
  const fs::path dir = TempDir("png");
  Place(Eigen::Vector3d(0, 0, 1.0), 0.0);
  Renderer r(m_, 200, 150);
  r.Render(d_);
  std::string error;
  ASSERT_TRUE(r.WritePng((dir / "f.png").string(), &error)) << error;
  EXPECT_FALSE(fs::exists(dir / "f.png.tmp"));
  auto png = Probe(dir / "f.png", "stream=codec_name,width,height", false);
  EXPECT_EQ(png["codec_name"], "png");
  EXPECT_EQ(png["width"], "200");
  EXPECT_EQ(png["height"], "150");
  // an unwritable place fails with a message and leaves nothing
  EXPECT_FALSE(r.WritePng((dir / "no_such_dir" / "f.png").string(), &error));
  EXPECT_NE(error.find("no_such_dir"), std::string::npos) << error;
  fs::remove_all(dir);
}

// VideoWriter: odd sizes are refused; an unfinished video leaves no file; frames are counted.
TEST(VideoWriterTest, RefusesOddSizesAndLeavesNoPartialFile) {
  const fs::path dir = TempDir("writer");
  EXPECT_THROW(VideoWriter((dir / "a.mp4").string(), 321, 240), std::invalid_argument);
  EXPECT_THROW(VideoWriter((dir / "a.mp4").string(), 0, 240), std::invalid_argument);
  std::vector<uint8_t> frame(64 * 48 * 3, 128);
  {
    VideoWriter w((dir / "b.mp4").string(), 64, 48);
    for (int i = 0; i < 5; ++i) w.WriteFrame(frame);
    EXPECT_EQ(w.frames_written(), 5);
    EXPECT_THROW(w.WriteFrame(std::vector<uint8_t>(10)), std::invalid_argument);
    // destroyed without Close: discarded
  }
  EXPECT_FALSE(fs::exists(dir / "b.mp4"));
  EXPECT_FALSE(fs::exists(dir / "b.mp4.tmp"));
  {
    VideoWriter w((dir / "c.mp4").string(), 64, 48, VideoOptions{});
    for (int i = 0; i < 7; ++i) w.WriteFrame(frame);
    std::string error;
    ASSERT_TRUE(w.Close(&error)) << error;
  }
  auto st = Probe(dir / "c.mp4", "stream=codec_name,nb_read_frames", true);
  EXPECT_EQ(st["codec_name"], "h264");
  EXPECT_EQ(st["nb_read_frames"], "7");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadsim
