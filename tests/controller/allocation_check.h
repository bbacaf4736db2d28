// A shared check for tests/controller and tests/plugin: an airframe's allocation inverts its mixer.
#ifndef QUADSIM_TESTS_CONTROLLER_ALLOCATION_CHECK_H_
#define QUADSIM_TESTS_CONTROLLER_ALLOCATION_CHECK_H_

#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "controller/vehicle/airframe.h"
#include "controller/vehicle/allocation.h"

namespace quadsim {

inline void ExpectAllocationInvertsMixer(const Airframe& af, const std::string& what) {
  SCOPED_TRACE(what);
  const Eigen::Matrix4d mixer = af.Mixer();
  const Eigen::Matrix4d alloc = af.Allocation();
  // allocation x mixer = identity and mixer x allocation = identity (round-off: the entries of
  // the product are sums of four terms of order 1; 1e-10 covers the 1e7 spread of magnitudes
  // between K_T and 1/K_D)
  EXPECT_LE((alloc * mixer - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LE((mixer * alloc - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-10);
  // a wrench round-trips through AllocateSquares and the mixer
  const Eigen::Vector4d wrench(14.7, 0.12, -0.3, 0.01);
  const Eigen::Vector4d s = AllocateSquares(af, wrench[0], wrench.tail<3>());
  EXPECT_LE((mixer * s - wrench).cwiseAbs().maxCoeff(), 1e-10 * wrench.cwiseAbs().maxCoeff());
}

}  // namespace quadsim

#endif  // QUADSIM_TESTS_CONTROLLER_ALLOCATION_CHECK_H_
