#include "apps/sweep_cmd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "analysis/cells.hpp"
#include "api/driver.hpp"
#include "apps/files.hpp"
#include "apps/identity.hpp"
#include "apps/out_folder.hpp"
#include "apps/progress.hpp"
#include "backend/backend.hpp"
#include "ensemble/distributed.hpp"
#include "ensemble/sweep.hpp"
#include "io/io.hpp"
#include "io/results_io.hpp"
#if PODIA_HAVE_RENDER
#include "render/render.hpp"
#endif

namespace podia {

namespace fs = std::filesystem;

int run_sweep(const SweepArgs& a, SweepOutcome* outcome) {
  // before any work: a file in the way is named now, not after the run (rank 0 writes, and
  // --out only has to be reachable from rank 0)
  if (Distributed::world().root() && !(a.dry_run && a.out.empty())) check_out(a.out);
  const driver::SweepRequest request{a.preset,    a.config,  "",        a.sets, a.isa,
                                     a.precision, a.backend, a.threads, a.chunk};
  const driver::PreparedSweep prepared = driver::prepare_sweep(request);  // preset < file < --set, checked
  const SweepSpec& spec = prepared.spec;
  const EngineOptions& opt = prepared.opt;
  const EngineConfig ecfg = spec.engine();
  const std::int64_t total = spec.runs();
  driver::check_sweep_caps(spec, a.allow_large);
  const Distributed world = Distributed::world();
  const std::unique_ptr<Backend> backend = make_backend(a.backend, ecfg, opt, world, spec.groups());
  check_same_everywhere(sweep_key(spec, opt.precision));  // before anything is written
  const auto make = [&](std::int64_t r) { return spec.make(r); };
  if (!world.root()) {
    // another rank of an MPI job: integrate the blocks rank 0 hands out; write nothing
    backend->run(0, 0, make, {});
    return 0;
  }
  if (a.dry_run) {
    std::printf("podia sweep: %lld runs, %s: checked; nothing written\n", (long long)total,
                driver::describe(driver::sweep_estimate(spec)).c_str());
    return 0;
  }
  if (!a.quiet)  // before the work: what it will take
    std::fprintf(stderr, "podia sweep: %lld runs, estimated %s\n", (long long)total,
                 driver::describe(driver::sweep_estimate(spec)).c_str());

  // the results are held in memory to the end: reserved now, before anything is written
  // (check_sweep_caps refused a sweep bigger than the machine's memory)
  std::vector<analysis::RunMeasures> all;
  try {
    all.reserve(std::size_t(total));
  } catch (const std::exception&) {  // std::bad_alloc, std::length_error
    throw ConfigError("sweep of " + std::to_string(total) + " runs: its results do not fit in memory");
  }
  const fs::path dir(a.out);
  const fs::path partial = dir / ".results.csv.partial";
  const fs::path final_results = dir / "results.csv";
  const fs::path identity_file = dir / kSweepIdentityFile;
  const auto lock = claim_out(dir);  // one podia per folder, from here to the end
  if (holds_run(dir))
    throw ConfigError("--out '" + a.out + "': holds a podia simulate run; a sweep needs its own folder");
  const nlohmann::json identity = work_identity("sweep", spec.to_json(), spec, a.precision);
  if (a.resume) {
    if (fs::exists(identity_file)) {
      const std::string d = identity_difference(read_identity(identity_file, "the sweep"), identity);
      if (!d.empty())
        throw ConfigError("--resume: " + a.out + " holds a different sweep (" + d +
                          "); rerun with the same configuration, or use another folder");
    } else if (fs::exists(partial) || fs::exists(final_results)) {
      throw ConfigError("--resume: " + a.out + " has no " + kSweepIdentityFile +
                        " (made by an older podia?), so it cannot be checked to be this sweep");
    }
    const fs::path kept = fs::exists(partial) ? partial : final_results;
    if (fs::exists(kept)) {
      try {
        const std::vector<analysis::RunMeasures> rows = read_results(kept.string(), spec);
        all.assign(rows.begin(), rows.end());
      } catch (const std::logic_error& e) {  // std::stod/stoll on a damaged row
        throw ConfigError("--resume: " + kept.string() +
                          " is damaged (a cell that is not a number); it cannot be resumed");
      }
    }
    if (std::int64_t(all.size()) > total)
      throw ConfigError("--resume: " + dir.string() + " holds more runs than this sweep has");
  } else if (holds_sweep(dir)) {
    throw ConfigError("--out '" + a.out + "': already holds a sweep (use --resume, or another folder)");
  }
  if (!fs::exists(identity_file)) io::write_atomic(identity_file, identity.dump(2) + "\n");
  const std::int64_t skip = std::int64_t(all.size());
  {
    // the checkpoint: a new file holding what was kept, renamed over the old one (never
    // rewritten in place, so a crash here leaves the old checkpoint whole), then appended to
    std::string text = results_header(spec);
    for (std::int64_t r = 0; r < skip; ++r) append_result(text, spec, r, all[std::size_t(r)]);
    io::write_atomic(partial, text);
  }
  Progress progress(total, a.quiet, skip);
  io::AppendFile checkpoint(partial, false);
  const auto on_block = [&](std::int64_t first, std::span<const analysis::RunMeasures> block) {
    std::string text;
    for (std::size_t i = 0; i < block.size(); ++i)
      append_result(text, spec, first + std::int64_t(i), block[i]);
    checkpoint.append(text);  // one checked write of whole rows: a kill keeps every row before it
    checkpoint.sync(1.0);     // on the disk too, at most once a second
    all.insert(all.end(), block.begin(), block.end());
    progress.advance(std::int64_t(block.size()));
  };
  backend->run(skip, total - skip, make, on_block);
  checkpoint.close();
  const double wall = progress.elapsed();

  // cells and limits
  driver::SweepFindings findings = driver::analyse_sweep(spec, all);
  const std::string cells_text = driver::cells_csv(spec, findings.cells);
  const nlohmann::json j = driver::sweep_metadata(request, spec, *backend, findings, skip, wall);
  const std::int64_t failed = findings.summary["failed"], bounced = findings.summary["bounce"];
  const bool grid2 = !findings.limits.is_null();
  // images of an earlier state of this folder would not match the new tables
  for (const char* img : kSweepImages) io::remove_file(dir / img);
  OutputSet files{dir};
  files.open("cells.csv") << cells_text;
  files.open("sweep.json") << j.dump(2) << '\n';
  files.commit();
  io::rename_into_place(partial, final_results);
#if PODIA_HAVE_RENDER
  if (a.images) render::render_sweep_dir(dir.string());
#endif
  if (!a.quiet) {
    std::printf(
        "podia sweep: %lld runs (%lld cells x %d) in %.2f s, %.0f runs/s, %s: "
        "%lld failed, %lld bounce -> %s\n",
        (long long)total, (long long)spec.cells(), spec.states, wall, j["runs_per_second"].get<double>(),
        backend->summary().c_str(), (long long)failed, (long long)bounced, a.out.c_str());
    if (grid2) {
      const auto& up = j["limits"]["upper"];
      if (!up["slope"].is_null())
        std::printf("  upper %s limit vs %s: slope %.3f (r2 %.3f, %d points)\n", spec.axes[1].name.c_str(),
                    spec.axes[0].name.c_str(), up["slope"].get<double>(),
                    up["r2"].is_null() ? 0.0 : up["r2"].get<double>(), up["points"].get<int>());
    }
  }
  if (const std::int64_t capped = findings.summary["capped_runs"]; capped > 0)
    std::fprintf(stderr, "%s\n",
                 driver::capped_warning("podia sweep", capped, findings.summary["capped_steps"],
                                        "results.csv capped_steps")
                     .c_str());
  if (outcome) {
    outcome->axes = spec.axes;
    outcome->limits = findings.curves;
    outcome->summary = j;
    outcome->cells = std::move(findings.cells);
    outcome->runs = std::move(all);
  }
  return 0;
}

}  // namespace podia
