// Links quadsim::controller alone (no MuJoCo) and includes its headers as the source tree does.
#include <cmath>
#include <cstdio>

#include "controller/control/flight_loop.h"
#include "controller/vehicle/airframe.h"
#include "controller/vehicle/allocation.h"

int main() {
  const quadsim::Airframe a = quadsim::Airframe::Thesis();
  const double w = a.HoverSpeed();  // 351.1 rad/s at 1.5 kg
  // Allocating the hover thrust gives four equal squares of the hover speed.
  const Eigen::Vector4d s = quadsim::AllocateSquares(a, a.mass * a.gravity, Eigen::Vector3d::Zero());
  const bool ok = std::abs(w - 351.1) < 0.05 && (s.cwiseSqrt().array() - w).abs().maxCoeff() < 1e-9;
  std::printf("hover speed %.1f rad/s: %s\n", w, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
