#include "apps/boundary_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "analysis/cells.hpp"
#include "api/driver.hpp"
#include "apps/files.hpp"
#include "apps/identity.hpp"
#include "apps/out_folder.hpp"
#include "backend/backend.hpp"
#include "config/boundary_config.hpp"
#include "ensemble/distributed.hpp"
#include "io/io.hpp"
#include "io/results_io.hpp"
#include "study/boundary.hpp"
#if PODIA_HAVE_RENDER
#include "render/boundary.hpp"
#endif

namespace podia {

namespace fs = std::filesystem;

namespace {

/// The checkpoint's rows are numbered in the order the probes were integrated (the search is
/// a pure function of the results, so the same order comes again on --resume); this spec
/// writes and reads them with results_io's functions: no axes, one run a "cell".
SweepSpec sequence_spec(const SweepSpec& grid) {
  SweepSpec s = grid;
  s.axes.clear();
  s.states = 1;
  return s;
}

std::string shown(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// Claims --out for this search: refuses a folder that holds a run, a sweep or (without
/// --resume) another search; with --resume, checks the recorded identity and reads the runs the
/// checkpoint holds. Writes the identity and the checkpoint's first rows (those runs).
std::vector<analysis::RunMeasures> resume_folder(const BoundaryArgs& a, const fs::path& dir,
                                                 const nlohmann::json& identity, const SweepSpec& seq,
                                                 std::string& original_partial) {
  const fs::path partial = dir / ".results.csv.partial";
  const fs::path identity_file = dir / kBoundaryIdentityFile;
  if (holds_run(dir))
    throw ConfigError("--out '" + a.out + "': holds a podia simulate run; a boundary needs its own folder");
  if (fs::exists(dir / ".podia-sweep.json"))
    throw ConfigError("--out '" + a.out + "': holds a podia sweep; a boundary needs its own folder");
  std::vector<analysis::RunMeasures> kept;
  if (a.resume) {
    if (fs::exists(identity_file)) {
      const std::string d = identity_difference(read_identity(identity_file, "the search"), identity);
      if (!d.empty())
        throw ConfigError("--resume: " + a.out + " holds a different boundary search (" + d +
                          "); rerun with the same configuration, or use another folder");
    } else if (fs::exists(partial) || fs::exists(dir / "results.csv")) {
      throw ConfigError("--resume: " + a.out + " has no " + kBoundaryIdentityFile +
                        ", so it cannot be checked to be this search");
    }
    if (fs::exists(partial)) {
      original_partial = io::read_input(partial, "the checkpoint", io::kTableBytes);  // byte for byte
      try {
        kept = read_results(partial.string(), seq);
      } catch (const std::logic_error&) {
        throw ConfigError("--resume: " + partial.string() +
                          " is damaged (a cell that is not a number); it cannot be resumed");
      }
    }
  } else if (holds_sweep(dir) || fs::exists(identity_file)) {
    throw ConfigError("--out '" + a.out +
                      "': already holds a boundary search (use --resume, or another folder)");
  }
  if (!fs::exists(identity_file)) io::write_atomic(identity_file, identity.dump(2) + "\n");
  std::string text = results_header(seq);
  for (std::size_t r = 0; r < kept.size(); ++r) append_result(text, seq, std::int64_t(r), kept[r]);
  io::write_atomic(partial, text);
  return kept;
}

/// The search's rounds on rank 0: the runs the checkpoint holds are taken from it, in order; the
/// rest are broadcast to the other ranks, integrated, and appended to the checkpoint as they finish.
struct CheckpointRounds {
  const BoundarySpec& spec;
  const SweepSpec& seq;  ///< the checkpoint's rows: one run a "cell", in the order integrated
  const std::vector<analysis::RunMeasures>& kept;
  Backend& backend;
  io::AppendFile& checkpoint;
  std::vector<std::int64_t>& current;  ///< this round's grid runs still to integrate
  const Backend::Make& make;
  bool quiet;
  std::int64_t sequence = 0;  ///< rows in the checkpoint so far
  double integrate_seconds = 0;
  std::int64_t integrated = 0;
  int round = 0;

  std::vector<analysis::RunMeasures> operator()(const std::vector<std::int64_t>& runs) {
    std::vector<analysis::RunMeasures> out(runs.size());
    const std::size_t reuse =
        std::min(runs.size(), kept.size() > std::size_t(sequence) ? kept.size() - std::size_t(sequence) : 0);
    std::copy(kept.begin() + sequence, kept.begin() + sequence + std::ptrdiff_t(reuse), out.begin());
    current.assign(runs.begin() + std::ptrdiff_t(reuse), runs.end());
    const std::int64_t base = sequence + std::int64_t(reuse);
    if (!current.empty()) {
      note_saved_before(base);  // a stop now reports the earlier rounds' rows too
      broadcast_runs(current);
      const auto r0 = std::chrono::steady_clock::now();
      backend.run(0, std::int64_t(current.size()), make,
                  [&](std::int64_t first, std::span<const analysis::RunMeasures> block) {
                    std::string text;
                    for (std::size_t i = 0; i < block.size(); ++i) {
                      append_result(text, seq, base + first + std::int64_t(i), block[i]);
                      out[reuse + std::size_t(first) + i] = block[i];
                    }
                    checkpoint.append(text);
                    checkpoint.sync(1.0);
                  });
      integrate_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      integrated += std::int64_t(current.size());
    }
    sequence += std::int64_t(runs.size());
    if (!quiet)
      std::fprintf(stderr, "podia boundary: round %d: %lld runs (%lld probes)%s\n", round,
                   (long long)runs.size(), (long long)(runs.size() / std::size_t(spec.starts)),
                   reuse ? ", some from the checkpoint" : "");
    ++round;
    return out;
  }
};

/// The finished search's files, results.csv last (a folder with it holds a finished search).
void write_outputs(const BoundaryArgs& a, const fs::path& dir, const driver::BoundaryTables& tables,
                   const nlohmann::json& j, bool has_outer) {
  for (const char* img : {"boundary.png"}) io::remove_file(dir / img);
  OutputSet files{dir};
  files.open("boundary.csv") << tables.boundary_csv;
  files.open("probes.csv") << tables.probes_csv;
  files.open("boundary.json") << j.dump(2) << '\n';
  files.open("results.csv") << tables.results_csv;
  files.commit();
  io::remove_file(dir / ".results.csv.partial");
#if PODIA_HAVE_RENDER
  if (a.images && has_outer) render::render_boundary_dir(dir.string(), a.over);
#else
  (void)a, (void)has_outer;
#endif
}

/// The summary: runs and rounds, then each crossing (one column) or each fit (several).
void print_summary(const BoundaryArgs& a, const BoundarySpec& spec, const BoundaryResult& R,
                   const nlohmann::json& j, double wall) {
  std::printf(
      "podia boundary: %lld runs in %d rounds (%zu probes; the grid at this resolution: %lld runs, %.1fx) "
      "in "
      "%.2f s, %.0f runs/s -> %s\n",
      (long long)R.runs, R.rounds, R.probes.size(), (long long)spec.grid_runs(), j["run_ratio"].get<double>(),
      wall, j["runs_per_second"].get<double>(), a.out.c_str());
  if (!spec.has_outer()) {
    for (const Crossing& x : R.crossings) {
      if (x.resolved())
        std::printf("  %-16s %s = %s  [%s, %s]\n", x.kind.c_str(), spec.inner().name.c_str(),
                    shown(x.estimate).c_str(), shown(x.lo).c_str(), shown(x.hi).c_str());
      else
        std::printf("  %-16s %s\n", x.kind.c_str(), x.note.c_str());
    }
    return;
  }
  const std::string outer = spec.grid.axes.front().name;
  for (const BoundaryFit& f : R.fits)
    std::printf("  %-16s %s vs %s: slope %s +- %s, intercept %s (%d columns)\n", f.kind.c_str(),
                spec.inner().name.c_str(), outer.c_str(), shown(f.curve.slope).c_str(),
                shown(1.96 * f.slope_se).c_str(), shown(f.curve.intercept).c_str(), f.curve.points);
}

}  // namespace

int run_boundary(const BoundaryArgs& a, BoundaryResult* out) {
  const Distributed world = Distributed::world();
  if (world.root() && !(a.dry_run && a.out.empty())) check_out(a.out);
  const driver::BoundaryRequest request{a.preset,    a.config,  "",        a.sets, a.isa,
                                        a.precision, a.backend, a.threads, a.chunk};
  const driver::PreparedBoundary prepared = driver::prepare_boundary(request);  // preset < file < --set
  const BoundarySpec& spec = prepared.spec;
  const EngineOptions& opt = prepared.opt;
  driver::check_boundary_caps(spec, a.allow_large);
  if (!a.over.empty() && !fs::exists(fs::path(a.over) / "cells.csv"))
    throw ConfigError("--over '" + a.over + "': not a podia sweep folder (no cells.csv)");
  const std::unique_ptr<Backend> backend =
      make_backend(a.backend, spec.grid.engine(), opt, world, spec.grid.groups());
  check_same_everywhere(sweep_key(spec.grid, opt.precision) ^ fingerprint(to_json(spec.settings).dump()));
  std::vector<std::int64_t> current;  // this round's grid runs
  const Backend::Make make = [&](std::int64_t r) { return spec.grid.make(current[std::size_t(r)]); };
  if (!world.root()) {  // another rank: integrate each round rank 0 broadcasts, until an empty one
    for (;;) {
      current.clear();
      broadcast_runs(current);
      if (current.empty()) return 0;
      backend->run(0, std::int64_t(current.size()), make, {});
    }
  }
  const std::int64_t scan_runs = std::int64_t(spec.columns()) * std::int64_t(spec.scan.size()) * spec.starts;
  if (a.dry_run) {
    std::printf(
        "podia boundary: %d column(s), at most %zu scan probes x %d starts each (%lld runs; seeded columns "
        "skip "
        "theirs), then bisection to %s (the grid would be %lld runs): checked; nothing written\n",
        spec.columns(), spec.scan.size(), spec.starts, (long long)scan_runs,
        shown(spec.settings.resolution).c_str(), (long long)spec.grid_runs());
    return 0;
  }

  const fs::path dir(a.out);
  const fs::path partial = dir / ".results.csv.partial";
  const fs::path identity_file = dir / kBoundaryIdentityFile;
  // what the folder held before, so that a search refused after its runs (no crossing) leaves
  // it as it was (docs/failure.md)
  const bool had_dir = fs::exists(dir);
  const bool had_identity = had_dir && fs::exists(identity_file);
  const bool had_partial = had_dir && fs::exists(partial);
  auto lock = claim_out(dir);
  const SweepSpec seq = sequence_spec(spec.grid);
  std::string original_partial;  // the checkpoint --resume found, byte for byte
  const std::vector<analysis::RunMeasures> kept = resume_folder(
      a, dir, work_identity("boundary", spec.to_json(), spec.grid, a.precision), seq, original_partial);
  io::AppendFile checkpoint(dir / ".results.csv.partial", false);
  if (!a.quiet)
    std::fprintf(stderr,
                 "podia boundary: %d column(s), scan of %zu probes x %d starts, bisection to %s on %s (%s)\n",
                 spec.columns(), spec.scan.size(), spec.starts, shown(spec.settings.resolution).c_str(),
                 spec.inner().name.c_str(), backend->summary().c_str());
  const auto t0 = std::chrono::steady_clock::now();
  CheckpointRounds rounds{spec, seq, kept, *backend, checkpoint, current, make, a.quiet};
  BoundaryResult R;
  try {
    R = find_boundaries(spec, [&rounds](const std::vector<std::int64_t>& runs) { return rounds(runs); });
  } catch (const ConfigError&) {
    // refused after its runs (no crossing in any column): exit 2 leaves the folder as it was.
    // The checkpoint this search made goes (or the one --resume found comes back, byte for
    // byte), so do the identity it wrote and the folder if it made it.
    current.clear();
    broadcast_runs(current);
    checkpoint.close();
    if (had_partial)
      io::write_atomic(partial, original_partial);
    else
      io::remove_file(partial);
    if (!had_identity) io::remove_file(identity_file);
    lock.reset();
    std::error_code ec;
    if (!had_dir) fs::remove(dir, ec);  // only if empty: nothing else is ever deleted
    throw;
  } catch (...) {
    current.clear();
    broadcast_runs(current);  // the other ranks stop
    throw;
  }
  current.clear();
  broadcast_runs(current);
  checkpoint.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const driver::BoundaryTables tables = driver::boundary_tables(spec, R);
  const nlohmann::json j =
      driver::boundary_metadata(request, spec, *backend, R, tables, std::int64_t(kept.size()), wall,
                                rounds.integrate_seconds, rounds.integrated);
  write_outputs(a, dir, tables, j, spec.has_outer());
  if (!a.quiet) print_summary(a, spec, R, j, wall);
  if (out) *out = std::move(R);
  return 0;
}

}  // namespace podia
