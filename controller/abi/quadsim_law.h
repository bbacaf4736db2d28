/* quadsim_law.h: the C ABI of a control law compiled into a shared library (docs/own-law.md).
 *
 * Pure C (C89 with <stddef.h>), no quadsim or Eigen type: a law written in C, C++, Rust, ...
 * builds against this one header and quadsim loads it with dlopen when a scenario says
 *
 *     controller: {plugin: path/to/liblaw.so, params: {k1: 2.0, ...}}
 *
 * (the path relative to the scenario file). A library exports every function below with C
 * linkage, under exactly these names. quadsim refuses (exit status 2, naming the library and the
 * symbol or key) a library that does not load, lacks a symbol, reports another ABI version,
 * declares a bad parameter list, or is given a parameter it does not declare or outside the
 * declared bounds. quadsim asks compute once at the initial state before flying: a non-finite
 * command, an unknown output kind or a C++ exception there is refused the same way; later it
 * ends the flight with status "diverged", the reason naming the library and the function (a
 * result, never a crash). Diagnostics (euler_desired, sliding) that are not finite are logged
 * as 0.
 *
 * A C++ exception must not leave these functions; one that does is caught at the boundary: from
 * create it is a refusal (exit 2, its message), from compute, commit or reset it ends the flight
 * as above. The library runs inside quadsim's process, with its rights, like a MuJoCo plugin: a
 * scenario that names one runs that native code and must be trusted like an executable. A crash
 * in it (SIGSEGV, SIGBUS, SIGABRT, ...) ends `quadsim run` with a message naming the library,
 * the function and the flight time (the partial outputs removed), and costs a study only that
 * flight (studies fly library laws in forked processes); a call that never returns is stopped
 * by the flight's time limit (`--time-limit`, docs/own-law.md).
 *
 * Calling contract (the same as the built-in laws', controller/control/flight_loop.h):
 *
 *     law = quadsim_law_create(&vehicle, names, values, n, error, size);   once per flight set-up
 *     quadsim_law_reset(law);                                               before each flight
 *     for k = 0, 1, ...   (t_k = k dt)
 *       quadsim_law_commit(law, &x_k, &r_k);        once per step, with the state at its start
 *       at every integrator stage s of the step:    (4 times with RK4)
 *         quadsim_law_compute(law, &x_s, &r_s, &out);
 *     quadsim_law_destroy(law);
 *
 * compute must not change the law's state (it is called at every stage and may be called from
 * several threads at once on one instance): keep integrators and differentiators in commit.
 * Instances are independent: quadsim creates one per flight and flies many in parallel.
 *
 * Units SI, angles in radians. World frame z up; ZYX Euler angles (phi, theta, psi) with
 * R_WB = Rz(psi) Ry(theta) Rx(phi); body rates P, Q, R in the body frame (docs/physics.md).
 */
#ifndef QUADSIM_LAW_H_
#define QUADSIM_LAW_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Every function below is exported even when the library builds with hidden visibility. */
#if defined(__GNUC__)
#define QUADSIM_LAW_EXPORT __attribute__((visibility("default")))
#else
#define QUADSIM_LAW_EXPORT
#endif

/* The version this header describes; quadsim_law_abi_version() must return it. */
#define QUADSIM_LAW_ABI_VERSION 1

/* What compute returns in quadsim_law_output.kind. */
#define QUADSIM_LAW_WRENCH 0 /* wrench = [T (N), tau_phi, tau_theta, tau_psi (N m)] */
#define QUADSIM_LAW_ROTORS 1 /* rotors = four squared rotor speeds Omega_i^2 (rad^2/s^2) */

/* One numeric parameter the law declares: its name (letters, digits, '_'), default and bounds
 * (lower <= default <= upper, all finite). quadsim checks scenario values against the bounds,
 * and `quadsim tune` searches within them. */
typedef struct quadsim_law_param {
  const char* name;
  double default_value;
  double lower;
  double upper;
  const char* description; /* one line, may be NULL */
} quadsim_law_param;

/* The vehicle the controller believes (the airframe of the scenario's model, with the
 * scenario's controller_mass), given once to create. */
typedef struct quadsim_law_vehicle {
  double mass;        /* kg */
  double gravity;     /* m/s^2 */
  double inertia[3];  /* kg m^2, I_xx, I_yy, I_zz about the COM */
  double arm_length;  /* m */
  double k_t;         /* N/(rad/s)^2, thrust constant */
  double k_d;         /* N m/(rad/s)^2, drag-torque constant */
  double j_r;         /* kg m^2, rotor inertia */
  double omega_max;   /* rad/s, top rotor speed */
  /* Mixer M, row-major: [T, tau_phi, tau_theta, tau_psi] = M [Omega_1^2 .. Omega_4^2]. */
  double mixer[16];
  /* The (4.53) limits quadsim's own laws clamp to: T in [0, thrust_max], |tau_phi|, |tau_theta|
   * <= torque_max[0..1], |tau_psi| <= torque_max[2]. A wrench law may clamp to them too. */
  double thrust_max;
  double torque_max[3];
} quadsim_law_vehicle;

/* The measured state at time t. */
typedef struct quadsim_law_state {
  double t;               /* s */
  double position[3];     /* m, world */
  double velocity[3];     /* m/s, world */
  double euler[3];        /* rad, phi, theta, psi */
  double body_rates[3];   /* rad/s, P, Q, R */
  double rotor_speeds[4]; /* rad/s, Omega_1..Omega_4 */
} quadsim_law_state;

/* The reference at time t (the scenario's trajectory). */
typedef struct quadsim_law_reference {
  double position[3];     /* m */
  double velocity[3];     /* m/s */
  double acceleration[3]; /* m/s^2 */
  double yaw, yaw_rate, yaw_acceleration; /* rad, rad/s, rad/s^2 */
} quadsim_law_reference;

/* What compute fills. quadsim zeroes it before every call. */
typedef struct quadsim_law_output {
  int kind;          /* QUADSIM_LAW_WRENCH or QUADSIM_LAW_ROTORS */
  double wrench[4];  /* kind WRENCH: T, tau_phi, tau_theta, tau_psi */
  double rotors[4];  /* kind ROTORS: Omega_i^2 */
  /* Diagnostics for the time series (optional, may stay 0): desired phi, theta, psi, and the
   * law's sliding variables of x, y, z, phi, theta, psi. */
  double euler_desired[3];
  double sliding[6];
} quadsim_law_output;

typedef struct quadsim_law quadsim_law; /* the library's own instance type */

/* Must return QUADSIM_LAW_ABI_VERSION of the header the library was built with. */
QUADSIM_LAW_EXPORT int quadsim_law_abi_version(void);
/* A short name for tables and metrics.json (letters, digits, '_', '-'), e.g. "sta". */
QUADSIM_LAW_EXPORT const char* quadsim_law_name(void);
/* The declared parameters: *count entries, valid for the library's lifetime. */
QUADSIM_LAW_EXPORT const quadsim_law_param* quadsim_law_params(size_t* count);
/* A new instance. names/values: every declared parameter, in declaration order, each with the
 * scenario's value or its default. On failure returns NULL and writes a message (at most
 * error_size bytes with the terminating 0) to error. */
QUADSIM_LAW_EXPORT quadsim_law* quadsim_law_create(const quadsim_law_vehicle* vehicle,
                                                   const char* const* names,
                                                   const double* values, size_t count,
                                                   char* error, size_t error_size);
/* Clears the instance's memory for a new flight. */
QUADSIM_LAW_EXPORT void quadsim_law_reset(quadsim_law* law);
/* Once per step, before the step starting at x->t is integrated (advances integrators). */
QUADSIM_LAW_EXPORT void quadsim_law_commit(quadsim_law* law, const quadsim_law_state* x,
                                           const quadsim_law_reference* r);
/* The command at one integrator stage. Returns 0, or non-zero when the law could not compute
 * a meaningful command (reported like a built-in law's fallback: the output must still be
 * finite). Must not change *law. */
QUADSIM_LAW_EXPORT int quadsim_law_compute(const quadsim_law* law, const quadsim_law_state* x,
                                           const quadsim_law_reference* r,
                                           quadsim_law_output* out);
QUADSIM_LAW_EXPORT void quadsim_law_destroy(quadsim_law* law);

#ifdef __cplusplus
}
#endif

#endif /* QUADSIM_LAW_H_ */
