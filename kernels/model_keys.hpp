#pragma once
/// The constants of one sea star, each declared once (the pattern of MuJoCo's mjxmacro.h).
///
///   X(key, type, default, check, sweep, unit, shown, meaning)
///
///   key      the TOML / --set key and the member of struct Model (kernels/params.hpp)
///   check    the allowed values, written with config/keys.hpp's helpers (gt(0), open(0, pi/2), ...)
///   sweep    lane: may differ between the lanes of one batch; fixed: one value per sweep
///   unit     in the model's units (L = l_max - l_min, F = k_p L, T = time; "-" none)
///   shown    the default as `podia keys` prints it when it is not the plain value ("" else)
///
/// Only config/ expands `check` and the columns after it; here they are tokens that are never
/// compiled, so kernels/ stays free of config/. Adding a key: one line here, then its use in
/// the kernel. Everything else (reading, checks, JSON, `podia keys`, sweep axes, docs/keys.md's
/// table) follows from the list.
#include <numbers>

#define PODIA_MODEL_KEYS(X)                                                                               \
  X(feet, int, 10, between(1, 100000), fixed, "-", "", "number of tube feet N")                           \
  X(spacing, double, 1.0, ge(0), lane, "L", "", "foot spacing d (0: a point mass, tilt frozen)")          \
  X(mg, double, 1.5, gt(0), lane, "F", "", "weight m g")                                                  \
  X(gamma, double, 50.0, gt(0), lane, "1/T", "", "damping ratio gamma; the mass is mu = mg / gamma")      \
  X(cx, double, 1.0, ge(0), lane, "F T/L", "", "linear damping of x")                                     \
  X(cy, double, 1.0, ge(0), lane, "F T/L", "", "linear damping of y")                                     \
  X(cb, double, 10.0, ge(0), lane, "F L T", "", "linear damping of the tilt beta")                        \
  X(l_min, double, 1.0, gt(0), lane, "L", "", "shortest foot length (push starts, pull ends)")            \
  X(l_max, double, 2.0, gt(0), lane, "L", "", "longest foot length (a longer foot detaches)")             \
  X(l_o, double, 1.5, ge(0), lane, "L", "", "rest length of the passive spring")                          \
  X(l_c, double, 1.9, gt(0), lane, "L", "", "length of the peak push force")                              \
  X(kp, double, 1.0, ge(0), lane, "F/L", "", "passive stiffness k_p")                                     \
  X(dtheta, double, std::numbers::pi / 6, open(0, std::numbers::pi / 2), lane, "rad", "pi/6",             \
    "step angle Delta_theta of the recovery stroke")                                                      \
  X(direction, double, 1.0, sign(), lane, "-", "", "global direction e: 1 (towards +x) or -1")            \
  X(tau, double, 0.0, ge(0), lane, "T", "", "recovery-stroke duration")                                   \
  X(bias, double, 0.0, open(-1, 1), lane, "-", "",                                                        \
    "push/pull bias b: peak forces F_push = F_max (1 + b), F_pull = F_max (1 - b)")                       \
  X(incline, double, 0.0, open(-180, 180), lane, "deg", "",                                               \
    "substrate angle alpha (0 level, 90 a wall, > 90 an overhang; < 0 downhill for e = +1)")              \
  X(adhesion, double, 0.0, ge(0), lane, "F", "",                                                          \
    "adhesion limit: an attached foot in tension beyond it lets go (0: no limit)")                        \
  X(friction, double, 0.0, ge(0), lane, "-", "",                                                          \
    "friction coefficient mu: a compressed foot whose tangential load exceeds mu times its "              \
    "compression lets go (0: no limit)")                                                                  \
  X(body_length, double, 10.0, ge(0), lane, "L", "N d", "body length D; the inertia is I = 0.04 mu D^2")  \
  X(switch_band, double, 0.001, ge(0), lane, "-", "0.001 (0 with step)",                                  \
    "hysteresis band eps of the push/pull switch: a foot keeps its mode until e sin theta is eps past 0 " \
    "the other way (switch_rule = hysteresis)")
