// Deliberately broken control-law libraries for test_own_law: one source, one shared library
// per defect (tests/CMakeLists.txt sets one BAD_* definition each).
//   BAD_VERSION   quadsim_law_abi_version() returns QUADSIM_LAW_ABI_VERSION + 1
//   BAD_SYMBOL    quadsim_law_commit is not exported
//   BAD_NAN_START compute returns NaN thrust from the start
//   BAD_NAN_LATER compute returns NaN thrust from t = 0.05 s on (mid-flight)
//   BAD_PARAMS    declares a parameter whose default lies outside its bounds
//   BAD_CREATE    create refuses with a message
//   BAD_ROTORS    a working law that commands the four rotors (hover feed-forward + PD on z)
//   BAD_OLD       quadsim_law_abi_version() returns QUADSIM_LAW_ABI_VERSION - 1 (an older build)
//   BAD_THROW_CREATE  create throws a C++ exception (std::runtime_error)
//   BAD_THROW     compute throws a C++ exception from t = 0.05 s on
//   BAD_SEGV      compute writes through a bad pointer (SIGSEGV) from t = 0.05 s on
//   BAD_ABORT     compute calls abort() (SIGABRT) from t = 0.05 s on
//   BAD_HANG      compute never returns from t = 0.05 s on
// Every one flies like BAD_NAN_LATER's law before its defect shows.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "controller/abi/quadsim_law.h"

struct quadsim_law {
  quadsim_law_vehicle v;
};

namespace {
#ifdef BAD_PARAMS
const quadsim_law_param kParams[] = {{"gain", 5.0, 0.0, 1.0, "default above the upper bound"}};
#else
const quadsim_law_param kParams[] = {{"gain", 1.0, 0.0, 10.0, "a gain"}};
#endif
}  // namespace

extern "C" {

int quadsim_law_abi_version(void) {
#if defined(BAD_VERSION)
  return QUADSIM_LAW_ABI_VERSION + 1;
#elif defined(BAD_OLD)
  return QUADSIM_LAW_ABI_VERSION - 1;
#else
  return QUADSIM_LAW_ABI_VERSION;
#endif
}
const char* quadsim_law_name(void) { return "bad"; }
const quadsim_law_param* quadsim_law_params(size_t* count) {
  *count = 1;
  return kParams;
}
quadsim_law* quadsim_law_create(const quadsim_law_vehicle* v, const char* const*, const double*,
                                size_t, char* error, size_t error_size) {
#if defined(BAD_CREATE)
  (void)v;
  std::snprintf(error, error_size, "gain schedule file not found");
  return nullptr;
#elif defined(BAD_THROW_CREATE)
  (void)v;
  (void)error;
  (void)error_size;
  throw std::runtime_error("gain table has 3 rows, expected 4");
#else
  (void)error;
  (void)error_size;
  quadsim_law* law = new (std::nothrow) quadsim_law;
  if (law != nullptr) law->v = *v;
  return law;
#endif
}
void quadsim_law_reset(quadsim_law*) {}
#ifndef BAD_SYMBOL
void quadsim_law_commit(quadsim_law*, const quadsim_law_state*, const quadsim_law_reference*) {}
#endif
int quadsim_law_compute(const quadsim_law* law, const quadsim_law_state* x,
                        const quadsim_law_reference* r, quadsim_law_output* out) {
  const double weight = law->v.mass * law->v.gravity;
  const double thrust =
      weight + law->v.mass * (4.0 * (r->position[2] - x->position[2]) - 3.0 * x->velocity[2]);
#if defined(BAD_ROTORS)
  out->kind = QUADSIM_LAW_ROTORS;
  for (int i = 0; i < 4; ++i) out->rotors[i] = thrust / (4.0 * law->v.k_t);
#else
  out->kind = QUADSIM_LAW_WRENCH;
  out->wrench[0] = thrust;
#endif
#if defined(BAD_NAN_START)
  out->wrench[0] = NAN;
#elif defined(BAD_NAN_LATER)
  if (x->t >= 0.05) out->wrench[0] = NAN;
#elif defined(BAD_THROW)
  if (x->t >= 0.05) throw std::runtime_error("matrix not invertible");
#elif defined(BAD_SEGV)
  // an address the compiler cannot see is invalid: a real SIGSEGV, not a trap instruction
  static volatile std::intptr_t address = 8;
  if (x->t >= 0.05) *reinterpret_cast<volatile int*>(address) = 1;
#elif defined(BAD_ABORT)
  if (x->t >= 0.05) std::abort();
#elif defined(BAD_HANG)
  static volatile int forever = 1;
  while (x->t >= 0.05 && forever) {
  }
#endif
  return 0;
}
void quadsim_law_destroy(quadsim_law* law) { delete law; }

}  // extern "C"
