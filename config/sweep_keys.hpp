#pragma once
/// The keys of a sweep's [sweep] and [perturb] tables, declared once (columns as in
/// kernels/model_keys.hpp). Besides these, every other key of [sweep] is a grid axis: a key of
/// [model], [measure] or [rule] whose sweep column says it may vary, given as
/// `KEY = {from = a, to = b, steps = n}` or as a list of values.
#include <cstdint>
#include <string>
#include <vector>

namespace podia {

using Levels = std::vector<double>;  ///< noise levels: {from, to, steps} or a list

#define PODIA_SWEEP_KEYS(X)                                                              \
  X(initial_states, int, 1, between(1, 1000000), fixed, "-", "",                         \
    "initial states a cell: state k is the k-th draw from seed, the same in every cell") \
  X(initial_states_file, std::string, "", choice(""), fixed, "-", "none",                \
    "a CSV of initial states instead (columns theta_0..theta_{N-1}, optional y0; one state a row)")

#define PODIA_PERTURB_KEYS(X)                                                  \
  X(theta0_std, Levels, {}, ge(0), fixed, "-", "none",                         \
    "Monte Carlo levels: std of the initial-angle noise, in theta_max = pi/3") \
  X(fmax_std, Levels, {}, ge(0), fixed, "-", "none",                           \
    "Monte Carlo levels: std of per-foot F_max noise, in F_max")               \
  X(runs, int, 20, between(1, 1000000), fixed, "-", "", "Monte Carlo runs a level")

}  // namespace podia
