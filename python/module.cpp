// podia._podia: the compiled half of the Python module, a thin layer over the public C++ API
// (<podia/podia.hpp>). The Python half (podia/__init__.py) turns what this returns into numpy
// arrays and pandas DataFrames. Nothing here prints.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "api/measures.hpp"
#include "podia/podia.hpp"

namespace py = pybind11;

namespace {

/// Set by SIGINT while a sweep runs with the GIL released; the next block of runs stops it.
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

/// Thrown out of the progress hook to stop a sweep (Ctrl-C, or the callback raised).
struct Stop {};

/// SIGINT sets g_interrupted while one of these lives (on the main thread only, where Python
/// itself handles signals); the earlier handler comes back after.
class SigintGuard {
 public:
  SigintGuard() {
    g_interrupted.store(false);
    const py::object threading = py::module_::import("threading");
    if (threading.attr("current_thread")().is(threading.attr("main_thread")())) {
      previous_ = std::signal(SIGINT, on_sigint);
      installed_ = true;
    }
  }
  ~SigintGuard() {
    if (installed_) std::signal(SIGINT, previous_);
  }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  void (*previous_)(int) = SIG_DFL;
  bool installed_ = false;
};

py::dict run_dict(const podia::api::Run& r) {
  py::dict d;
  d["feet"] = r.feet;
  d["columns"] = r.columns;
  const py::ssize_t rows = py::ssize_t(r.rows()), cols = py::ssize_t(r.columns.size());
  py::array_t<double> samples({rows, cols});
  std::copy(r.samples.begin(), r.samples.end(), samples.mutable_data());
  d["samples"] = samples;
  py::list t, foot, kind;
  for (const auto& e : r.events) {
    t.append(e.t);
    foot.append(e.foot);
    kind.append(e.kind);
  }
  d["event_t"] = t;
  d["event_foot"] = foot;
  d["event_kind"] = kind;
  d["status"] = r.status;
  d["failure"] = r.failure;
  d["failure_time"] = r.failure_time;
  d["gait"] = r.gait;
  d["measures_json"] = r.measures_json;
  d["parameters_json"] = r.parameters_json;
  d["json"] = r.json;
  return d;
}

py::dict sweep_dict(const podia::api::SweepResult& r) {
  py::dict d;
  d["results_csv"] = r.results_csv;
  d["cells_csv"] = r.cells_csv;
  d["metadata_json"] = r.metadata_json;
  d["runs"] = r.runs;
  d["cells"] = r.cells;
  return d;
}

py::dict boundary_dict(const podia::api::BoundaryResult& r) {
  py::dict d;
  d["boundary_csv"] = r.boundary_csv;
  d["probes_csv"] = r.probes_csv;
  d["results_csv"] = r.results_csv;
  d["metadata_json"] = r.metadata_json;
  d["runs"] = r.runs;
  d["grid_runs"] = r.grid_runs;
  d["outer"] = r.outer;
  d["inner"] = r.inner;
  py::list fits;
  for (const auto& f : r.fits) {
    py::dict x;
    x["kind"] = f.kind;
    x["slope"] = f.slope;
    x["slope_lo"] = f.slope_lo;
    x["slope_hi"] = f.slope_hi;
    x["intercept"] = f.intercept;
    x["intercept_lo"] = f.intercept_lo;
    x["intercept_hi"] = f.intercept_hi;
    x["points"] = f.points;
    fits.append(x);
  }
  d["fits"] = fits;
  return d;
}

/// Options of a sweep or a boundary search from the Python call's arguments.
podia::api::SweepOptions options(const std::string& preset, const std::string& config,
                                 const std::string& config_text, const std::vector<std::string>& sets,
                                 int threads, int chunk, const std::string& precision, const std::string& isa,
                                 const std::string& backend, bool allow_large) {
  podia::api::SweepOptions o;
  o.preset = preset;
  o.config = config;
  o.config_text = config_text;
  o.set = sets;
  o.threads = threads;
  o.chunk = chunk;
  o.precision = precision;
  o.isa = isa;
  o.backend = backend;
  o.allow_large = allow_large;
  return o;
}

/// Runs `work(o)` with the GIL released, calling `progress(done, total)` (with the GIL) after
/// every block of runs; Ctrl-C, or an exception the callback raises, stops it.
template <class Work>
auto interruptible(podia::api::SweepOptions& o, const std::optional<py::function>& progress, Work&& work) {
  std::exception_ptr raised;  // what the callback raised, rethrown with the GIL held
  o.progress = [&](std::int64_t done, std::int64_t total) {
    if (g_interrupted.load()) throw Stop{};
    if (!progress) return;
    py::gil_scoped_acquire gil;
    try {
      (*progress)(done, total);
    } catch (py::error_already_set&) {
      raised = std::current_exception();
      throw Stop{};
    }
  };
  SigintGuard guard;
  decltype(work(o)) r;
  try {
    py::gil_scoped_release release;
    r = work(o);
  } catch (const Stop&) {
    if (raised) std::rethrow_exception(raised);
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  if (g_interrupted.load()) {  // Ctrl-C during the last block: still an interruption
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return r;
}

/// One simulate, interruptible: the run integrates on a thread of its own while this (the
/// caller's) thread waits with the GIL released, waking every 0.1 s to let Python handle its
/// signals (PyErr_CheckSignals: Ctrl-C raises KeyboardInterrupt here) and to call
/// `progress(t, t_end)`. On an interruption, or an exception from `progress`, the run is told
/// to stop at its next sample; if it is past its samples (the verdict's pass), it finishes in
/// the background and its result is dropped, so the call returns within about 0.1 s either way.
struct SimulateJob {
  podia::api::SimulateOptions options;
  std::atomic<bool> stop{false};
  std::atomic<double> t{0}, t_end{0};
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  podia::api::Run result;
  std::exception_ptr error;
};

podia::api::Run simulate_interruptible(const std::string& preset, const std::string& config,
                                       const std::vector<std::string>& sets, bool allow_large,
                                       const std::optional<py::function>& progress) {
  auto job = std::make_shared<SimulateJob>();
  SimulateJob* j = job.get();
  j->options.preset = preset;
  j->options.config = config;
  j->options.set = sets;
  j->options.allow_large = allow_large;
  j->options.progress = [j](double t, double t_end) {
    if (j->stop.load()) throw Stop{};
    j->t.store(t);
    j->t_end.store(t_end);
  };
  std::thread worker([job] {
    try {
      job->result = podia::api::simulate(job->options);
    } catch (...) {
      job->error = std::current_exception();
    }
    const std::lock_guard lock(job->m);
    job->done = true;
    job->cv.notify_all();
  });
  double reported = -1;
  for (;;) {
    bool finished = false;
    {
      py::gil_scoped_release release;
      std::unique_lock lock(j->m);
      finished = j->cv.wait_for(lock, std::chrono::milliseconds(100), [j] { return j->done; });
    }
    if (finished) break;
    bool raised = PyErr_CheckSignals() != 0;  // Ctrl-C: KeyboardInterrupt is now set
    if (!raised && progress && j->t.load() != reported) {
      reported = j->t.load();
      try {
        (*progress)(reported, j->t_end.load());
      } catch (py::error_already_set& e) {
        e.restore();
        raised = true;
      }
    }
    if (raised) {
      j->stop.store(true);
      {
        py::gil_scoped_release release;
        std::unique_lock lock(j->m);
        finished = j->cv.wait_for(lock, std::chrono::milliseconds(500), [j] { return j->done; });
      }
      if (finished)
        worker.join();
      else
        worker.detach();  // in the verdict's pass: it ends by itself; `job` keeps what it uses alive
      throw py::error_already_set();
    }
  }
  worker.join();
  if (job->error) {
    try {
      std::rethrow_exception(job->error);
    } catch (const Stop&) {  // cannot happen without stop: treated as an interruption
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
  }
  if (progress && j->t_end.load() > 0 && reported != j->t_end.load())
    (*progress)(j->t.load(), j->t_end.load());  // the last sample, so a bar ends full
  return std::move(job->result);
}

/// Binds a search over a grid (`podia.sweep`, `podia.boundary`): the same arguments, run with
/// the GIL released and Ctrl-C honoured; `to_dict` turns its result into a dict.
template <class Result>
void def_search(py::module_& m, const char* name, Result (*run)(const podia::api::SweepOptions&),
                py::dict (*to_dict)(const Result&)) {
  m.def(
      name,
      [run, to_dict](const std::string& preset, const std::string& config, const std::string& config_text,
                     const std::vector<std::string>& sets, int threads, int chunk,
                     const std::string& precision, const std::string& isa, const std::string& backend,
                     std::optional<py::function> progress, bool allow_large) {
        podia::api::SweepOptions o =
            options(preset, config, config_text, sets, threads, chunk, precision, isa, backend, allow_large);
        return to_dict(interruptible(o, progress, run));
      },
      py::arg("preset"), py::arg("config"), py::arg("config_text"), py::arg("sets"), py::arg("threads"),
      py::arg("chunk"), py::arg("precision"), py::arg("isa"), py::arg("backend"), py::arg("progress"),
      py::arg("allow_large") = false);
}

}  // namespace

PYBIND11_MODULE(_podia, m) {
  m.doc() = "podia's compiled core; use the podia package (podia.simulate, podia.sweep, podia.keys)";
  // config/'s ConfigError, through the public API: the command's message, as ValueError
  py::register_exception<podia::api::InvalidInput>(m, "InvalidInput", PyExc_ValueError);

  m.def("version", &podia::api::version);
  m.def("keys", [] {
    py::list out;
    for (const auto& k : podia::api::keys()) {
      py::dict d;
      d["key"] = k.key;
      d["table"] = k.table;
      d["name"] = k.name;
      d["type"] = k.type;
      d["default"] = k.defaults;
      d["range"] = k.range;
      d["unit"] = k.unit;
      d["sweep"] = k.sweep;
      d["meaning"] = k.meaning;
      out.append(d);
    }
    return out;
  });
  m.def("measures", [] {
    py::list out;
    for (const auto& r : podia::driver::measure_table()) {
      py::dict d;
      d["table"] = r.table;
      d["column"] = r.column;
      d["type"] = r.type;
      d["unit"] = r.unit;
      d["meaning"] = r.meaning;
      out.append(d);
    }
    return out;
  });
  m.def(
      "simulate",
      [](const std::string& preset, const std::string& config, const std::vector<std::string>& sets,
         bool allow_large, std::optional<py::function> progress) {
        return run_dict(simulate_interruptible(preset, config, sets, allow_large, progress));
      },
      py::arg("preset"), py::arg("config"), py::arg("sets"), py::arg("allow_large") = false,
      py::arg("progress") = py::none());
  def_search(m, "sweep", &podia::api::sweep, &sweep_dict);
  def_search(m, "boundary", &podia::api::boundary, &boundary_dict);
}
