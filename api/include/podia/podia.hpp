#pragma once
/// podia as a library: one run, a sweep, the parameter table. Plain types only (strings,
/// numbers, vectors); the tables a sweep writes come as the same CSV text `podia sweep`
/// writes, and JSON documents as text, so this header needs nothing but the standard library.
///
///   #include <podia/podia.hpp>
///   podia::api::SweepOptions o;
///   o.preset = "phase-mg-fmax";
///   o.set = {"sweep.mg=[1.5]", "sweep.initial_states=2", "t_end=10"};
///   const podia::api::SweepResult r = podia::api::sweep(o);  // r.results_csv, r.cells_csv
///
/// In CMake: find_package(podia) and target_link_libraries(app podia::podia).
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace podia::api {

/// A bad key or value: the message names the key and its range, in the command's words.
struct InvalidInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// One row of the parameter table (`podia keys`).
struct Key {
  std::string key;       ///< dotted: "model.mg"
  std::string table;     ///< model, measure, rule, sweep or perturb
  std::string name;      ///< inside its table: "mg"
  std::string type;      ///< number, whole number, word, list, number or list
  std::string defaults;  ///< the default, as printed
  std::string range;     ///< "> 0", "flat | wavy | stairs", ...
  std::string unit;
  std::string sweep;  ///< yes, yes (grouped), no
  std::string meaning;
};

/// Every key, table by table.
std::vector<Key> keys();

/// The podia version every output records (e.g. "0.1.0+e01aa03").
std::string version();

/// What one run is made of, as `podia simulate` takes it: preset < config file < set.
struct SimulateOptions {
  std::string preset = "crawl";  ///< a run preset, or empty
  std::string config;            ///< a TOML file, or empty
  std::vector<std::string> set;  ///< "key=value" as --set (TOML values): "mg=2", "rule.beta_max=0.3"
  bool allow_large = false;      ///< run even over the command's caps on steps and memory
  /// Called as progress(t, t_end) after every sample of the run, from the thread that calls
  /// simulate; an exception it throws stops the run and leaves simulate (the Python module's
  /// progress= and Ctrl-C). The verdict's pass after the samples calls nothing.
  std::function<void(double t, double t_end)> progress;
};

/// One event of a run.
struct Event {
  double t;
  int foot;
  std::string kind;  ///< detach, attach, push, pull or touch
};

/// One run: its samples, events, verdict and measures.
struct Run {
  int feet = 0;
  std::vector<std::string> columns;  ///< t, x, y, beta, W, theta_0.., l_0.., fa_0.. (trajectory.csv's)
  std::vector<double> samples;       ///< one row a sample_dt: (rows x columns), row-major
  std::vector<Event> events;
  std::string status;                                    ///< ok or failed
  std::string failure;                                   ///< none, nonfinite, touch, stall, tilt
  double failure_time = 0;                               ///< NaN unless failed
  std::string gait;                                      ///< crawl, bounce or none
  std::vector<std::pair<std::string, double>> measures;  ///< the numeric measures (run.json's "measures")
  std::string measures_json;                             ///< run.json's "measures", whole
  std::string parameters_json;  ///< the resolved parameters (run.json's "parameters")
  std::string json;             ///< run.json's content, less the wall time and the final state
  std::size_t rows() const { return columns.empty() ? 0 : samples.size() / columns.size(); }
};

/// Integrates one run on the scalar reference path, as `podia simulate` does, without
/// writing anything. Throws InvalidInput on a bad key or value.
Run simulate(const SimulateOptions& o);

/// What a sweep is made of, as `podia sweep` takes it: preset < config < set.
struct SweepOptions {
  std::string preset;                ///< a sweep preset, or empty
  std::string config;                ///< a TOML file, or empty
  std::string config_text;           ///< or the config as TOML text (when `config` is empty)
  std::vector<std::string> set;      ///< "key=value" as --set; a bare key means model.KEY
  int threads = 0;                   ///< 0: every core
  int chunk = 64;                    ///< runs per chunk
  std::string precision = "double";  ///< double or float
  std::string isa = "auto";          ///< auto, scalar, sse2, avx2, avx512
  std::string backend = "cpu";       ///< cpu, cuda or auto
  bool allow_large = false;          ///< run even over the command's caps on steps and memory
  /// Called after every block of finished runs with (runs done, runs in all), on one thread
  /// at a time (not always the caller's); an exception it throws stops the sweep and comes
  /// out of sweep().
  std::function<void(std::int64_t, std::int64_t)> progress;
};

/// A finished sweep.
struct SweepResult {
  std::string results_csv;    ///< results.csv, byte for byte what `podia sweep` writes
  std::string cells_csv;      ///< cells.csv
  std::string metadata_json;  ///< sweep.json
  std::int64_t runs = 0, cells = 0;
  std::int64_t failed = 0, bounce = 0, crawl = 0;  ///< run counts
};

/// Runs a whole sweep in this process, without writing anything. Throws InvalidInput on a
/// bad key or value, or when the estimated work is over the command's caps (unless
/// `allow_large`), before any work.
SweepResult sweep(const SweepOptions& o);

/// What a boundary search is made of, as `podia boundary` takes it: preset < config < set (a
/// sweep's tables plus [boundary]), and where to run it (SweepOptions' members mean the same;
/// `progress` is called with (runs done, 0): a search does not know its total in advance).
using BoundaryOptions = SweepOptions;

/// One crossing of one column (a row of boundary.csv).
struct Crossing {
  double outer = 0;       ///< the outer axis' value (0 without an outer axis)
  std::string kind;       ///< lower, upper, transition, transition_back, rise, fall; or no_*
  double estimate = 0;    ///< NaN where the column has no crossing of this kind
  double lo = 0, hi = 0;  ///< its 95% interval
  int probes = 0;         ///< probes of its bracket
  std::string note;       ///< why it is unresolved, if it is
};

/// One boundary kind against the outer axis: a least-squares line with 95% intervals.
struct BoundaryFit {
  std::string kind;
  double slope = 0, slope_lo = 0, slope_hi = 0;
  double intercept = 0, intercept_lo = 0, intercept_hi = 0;
  int points = 0;  ///< columns it fits
};

/// A finished boundary search.
struct BoundaryResult {
  std::string outer, inner;         ///< the axes' names (outer empty for a 1-axis search)
  std::vector<Crossing> crossings;  ///< column by column, inner ascending
  std::vector<BoundaryFit> fits;    ///< empty without an outer axis
  std::string boundary_csv;         ///< boundary.csv, byte for byte what `podia boundary` writes
  std::string probes_csv;           ///< probes.csv
  std::string results_csv;          ///< results.csv (the probes' runs)
  std::string metadata_json;        ///< boundary.json
  std::int64_t runs = 0;            ///< runs integrated
  std::int64_t grid_runs = 0;       ///< what the grid at this resolution would take
};

/// Runs a whole boundary search in this process, without writing anything. Throws InvalidInput
/// on a bad key or value (or no crossing in range, or over the caps), before any work where it can.
BoundaryResult boundary(const BoundaryOptions& o);

}  // namespace podia::api
