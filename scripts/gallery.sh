#!/usr/bin/env bash
# Regenerates media/ (the README gallery) from the shipped thesis scenarios:
#   media/<trajectory>_path3d.png   3D path with its reference (quadsim's path3d figure)
#   media/<trajectory>_frame.png    the rendered scene at the end of the flight (fixed camera,
#                                   640x480: desired path blue, flown trail orange)
#   media/eight_clip.mp4            8 s of the figure eight, 640x480 30 fps H.264 (browser-ready)
#   media/eight_clip_poster.png     a frame of that clip (poster image for the README)
#   media/dryden_crosswind_clip.mp4 the first 12 s of the circle in Dryden air (chase camera)
#   media/ground_effect_clip.mp4    the 4 s take-off in ground effect (fixed camera)
# for <trajectory> in setpoint, circle, eight, helix (thesis 5.3.1-5.3.4), and the same two files
# for dryden_crosswind and ground_effect (moving air and aerodynamics, docs/physics.md) and
# rotor_fault (rotor 1 loses 30 % at 5 s; the frame shows the HUD's fault line), and
#   media/<model>_chase.png         the micro (crazyflie) and heavy-lift quadrotor on the thesis
#                                   circle at 8 s, chase camera (it frames each at its own size)
#   media/<model>_clip.mp4          their first 8 s, 480x360 30 fps
#
# Usage: scripts/gallery.sh            (builds ./build with scripts/build.sh if quadsim is missing)
#        QUADSIM_BUILD_DIR=/path/to/build scripts/gallery.sh   (use another build)
# Needs ffmpeg (scripts/setup.sh installs it) for the poster frame. Fails if media/ would
# exceed 5 MB.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${QUADSIM_BUILD_DIR:-$root/build}
quadsim=$build/apps/quadsim
if [[ ! -x $quadsim ]]; then
  if [[ -n ${QUADSIM_BUILD_DIR:-} ]]; then
    echo "gallery.sh: $quadsim not found (QUADSIM_BUILD_DIR=$QUADSIM_BUILD_DIR)" >&2
    exit 1
  fi
  bash scripts/build.sh
fi
command -v ffmpeg >/dev/null || { echo "gallery.sh: ffmpeg not found (run scripts/setup.sh)" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/media"

# Stills: the whole flight with a 10 fps video (only its last frame is kept; the flown trail is
# sampled at the frame rate, 0.1 s, fine for these speeds) from the fixed camera.
for s in setpoint circle eight helix dryden_crosswind ground_effect rotor_fault; do
  echo "gallery: $s"
  "$quadsim" run "apps/scenarios/$s.yaml" --out "$work/$s" --quiet \
    --set video.enabled=true --set video.camera=fixed --set video.fps=10 \
    --set video.width=640 --set video.height=480
  cp "$work/$s/path3d.png" "$work/media/${s}_path3d.png"
  cp "$work/$s/last_frame.png" "$work/media/${s}_frame.png"
done

# The clip: the first 8 s of the figure eight (more than one lap at omega = 1 rad/s).
echo "gallery: clip"
"$quadsim" run apps/scenarios/eight.yaml --out "$work/clip" --quiet \
  --set duration=8 --set video.enabled=true --set video.camera=fixed --set video.fps=30 \
  --set video.width=640 --set video.height=480 --set video.crf=28
cp "$work/clip/video.mp4" "$work/media/eight_clip.mp4"
ffmpeg -loglevel error -y -ss 7 -i "$work/clip/video.mp4" -frames:v 1 "$work/media/eight_clip_poster.png"

# Moving air and aerodynamics (issue 12): two short clips, 640x480 30 fps.
echo "gallery: air clips"
"$quadsim" run apps/scenarios/dryden_crosswind.yaml --out "$work/dryden_clip" --quiet \
  --set duration=12 --set video.enabled=true --set video.camera=chase --set video.fps=30 \
  --set video.width=640 --set video.height=480 --set video.crf=28
cp "$work/dryden_clip/video.mp4" "$work/media/dryden_crosswind_clip.mp4"
"$quadsim" run apps/scenarios/ground_effect.yaml --out "$work/ge_clip" --quiet \
  --set duration=4 --set video.enabled=true --set video.camera=fixed --set video.fps=30 \
  --set video.width=640 --set video.height=480 --set video.crf=28
cp "$work/ge_clip/video.mp4" "$work/media/ground_effect_clip.mp4"
# The micro and the heavy-lift quadrotor (models/crazyflie.xml, models/heavy_lift.xml).
for m in crazyflie heavy_lift; do
  echo "gallery: $m"
  "$quadsim" run "apps/scenarios/${m}_circle.yaml" --out "$work/$m" --quiet \
    --set duration=8 --set video.enabled=true --set video.camera=chase --set video.fps=30 \
    --set video.width=480 --set video.height=360 --set video.crf=30 --set figures.enabled=false
  cp "$work/$m/video.mp4" "$work/media/${m}_clip.mp4"
  cp "$work/$m/last_frame.png" "$work/media/${m}_chase.png"
done

# the study figures in media/ are not the gallery's (scripts/reproduce.sh writes media/rates_*.png):
# kept as they are
for f in media/rates_*.png; do
  [[ -e $f ]] && cp "$f" "$work/media/"
done
total=$(du -cb "$work"/media/* | tail -1 | cut -f1)
if (( total > 5 * 1024 * 1024 )); then
  echo "gallery.sh: media would be $total bytes, over the 5 MB budget" >&2
  exit 1
fi
# replace media/ only now that everything was made
rm -rf media.new
mv "$work/media" media.new
rm -rf media
mv media.new media
echo "gallery: media/ ($total bytes):"
ls -l media
