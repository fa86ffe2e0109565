#include "apps/reproduce_report.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "analysis/claims.hpp"
#include "analysis/rule.hpp"
#include "apps/report_text.hpp"
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia {
namespace {

namespace fs = std::filesystem;
using analysis::Verdict;
using report::cell;
using report::num;

std::string host_line(int threads) {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  std::string cpu = "?";
  std::ifstream ci("/proc/cpuinfo");
  for (std::string l; std::getline(ci, l);)
    if (l.rfind("model name", 0) == 0) {
      cpu = l.substr(l.find(':') + 2);
      break;
    }
  std::string load = "?";
  std::ifstream li("/proc/loadavg");
  if (li) {
    double l1 = 0;
    li >> l1;
    load = num(l1, 3);
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return std::string(host) + ", " + cpu + ", " + std::to_string(hw) + " hardware threads, " +
         (threads > 0 ? std::to_string(threads) : std::string("all")) + " used, load average " + load +
         " at the end";
}

/// "stage s; ...; statistics (bootstraps) s": where the time went.
std::string where_time(const StudyResults& R) {
  double stats_s = 0;
  std::string out;
  for (const auto& [what, sec] : R.spent)
    if (what == "statistics")
      stats_s += sec;
    else
      out += (out.empty() ? "" : "; ") + what + " " + num(sec, 3) + " s";
  return out + "; statistics (bootstraps) " + num(stats_s, 3) + " s";
}

void preamble(std::ostringstream& md, const ReproduceArgs& a, const ReproduceSizes& Z, const StudyResults& R,
              double wall) {
  const std::string pct = num(100 * Z.level, 3) + "%";
  md << "# podia reproduces *Sea star inspired crawling and bouncing*\n\n"
     << "podia " << PODIA_VERSION << ", " << (a.quick ? "quick (coarse grids, fewer runs)" : "full study")
     << ". The report took " << num(wall, 3) << " s on " << host_line(a.threads)
     << ". Where the time went: " << where_time(R) << ".\n\n"
     << "The model is docs/model.md's (the paper's, with its sign fix); the failure rule docs/model.md §4's "
        "defaults (`"
     << analysis::to_json(analysis::Rule{}).dump() << "`). Each verdict comes from its interval (" << pct
     << (a.quick ? "; the quick study uses 99% intervals so that its calls are conservative" : "")
     << "): **agrees** when the whole interval is on the paper's side of the rule, **differs** when it is "
     << "wholly on the other side, *inconclusive* when it spans the decision point. A fraction's interval is "
     << "Wilson's, a difference of fractions Newcombe's, a mean, ratio or correlation a seeded percentile "
     << "bootstrap (" << Z.replicates << " replicates), a stability limit a bootstrap over each cell's runs "
     << "widened by the grid step, a slope of the boundary search's columns a regression t interval. A "
     << "deterministic measurement of one run has no interval. See docs/reproduce.md for every rule.\n\n"
     << (a.units == "asterias"
             ? "The runs' figures (runs/*/run.png) are labelled in the paper's Table 1 units (mm, s, mN; "
               "docs/model.md §7); every number in this report is in model units.\n\n"
             : "")
     << "Sizes: " << Z.starts << " random starts at each of F_max = 1 and 1.35; " << Z.mc_runs
     << " runs a noise level; phase planes " << Z.mg_steps << " mg x " << Z.fmax_steps << " F_max, "
     << Z.gamma_steps << " gamma x " << Z.fmax_steps << " F_max, " << Z.gamma_steps << " gamma x "
     << Z.mg_steps << " mg, " << Z.states << " initial states a cell.\n\n";
}

std::string estimate_text(const analysis::Estimate& e) {
  return e.exact ? num(e.value) + " (exact)" : num(e.value) + " [" + num(e.lo) + ", " + num(e.hi) + "]";
}

std::string verdict_text(Verdict v) {
  return v == Verdict::differs ? "**differs**" : std::string(analysis::to_string(v));
}

/// The verdicts of one source's claims: on the ensemble (count) and on the paper's protocol.
struct Counts {
  std::array<int, 4> ensemble{}, paper{};
};

/// One source's claims as a table.
Counts claims_table(std::ostringstream& md, analysis::Source src, const Measurements& got,
                    const std::string& pct) {
  Counts count;
  md << "| claim | where | the paper says | podia measures | runs | estimate [" << pct
     << " interval] | rule | verdict | on the paper's start | measured "
        "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const analysis::ClaimSpec& c : analysis::claims()) {
    if (c.source != src) continue;
    const auto it = got.find(std::string(c.id));
    Verdict v = Verdict::not_run;
    std::string est = "-", n = "-", measured, paper = "-";
    if (it != got.end()) {
      const analysis::Estimate& e = it->second.e;
      v = analysis::decide(e, c.decision);
      est = estimate_text(e);
      n = std::to_string(e.n);
      measured = it->second.text;
      if (const auto& p = it->second.paper) {
        const Verdict pv = analysis::decide(p->e, c.decision);
        ++count.paper[int(pv)];
        paper = verdict_text(pv) + ": " + estimate_text(p->e) + ", n = " + std::to_string(p->e.n) + "; " +
                p->text;
      }
    } else {
      measured = c.why_not.empty() ? std::string("not computed by this report") : std::string(c.why_not);
    }
    ++count.ensemble[int(v)];
    const std::string how = c.why_not.empty() ? cell(c.measure) + "; " + cell(c.statistic) : std::string("-");
    md << "| `" << c.id << "` | " << cell(c.where) << " | " << cell(c.says) << " | " << how << " | " << n
       << " | " << est << " | " << (v == Verdict::not_run ? std::string("-") : analysis::describe(c.decision))
       << " | " << verdict_text(v) << " | " << cell(paper) << " | " << cell(measured) << " |\n";
  }
  return count;
}

void figures(std::ostringstream& md) {
  md << "\n## Figures\n\n";
  for (const RunStudy& r : run_studies_list())
    md << "- `" << r.name() << "`: ![" << r.name() << "](runs/" << r.name() << "/run.png)\n";
  md << "- `stand`: the standing foot's trace and cycle times in `runs/stand/` (`trace.csv`, `cycles.csv`)\n";
  for (const char* s : {"robust-ic", "robust-fmax", "robust-ic-bounce", "robust-fmax-bounce"})
    md << "- `" << s << "`: ![" << s << "](" << s << "/robustness.png)\n";
  for (const SweepStudy& s : sweep_studies()) {
    if (!s.phase_plane) continue;
    const std::string f(s.folder);
    md << "- `" << f << "`: ![gait](" << f << "/phase_gait.png) ![bounce](" << f << "/phase_bounce.png) ![p]("
       << f << "/phase_p.png) ![failures](" << f << "/phase_fail.png) ![cost](" << f
       << "/cost_locomotion.png)\n";
  }
  md << "- `boundary-mg-fmax`: ![boundary](boundary-mg-fmax/boundary.png) (podia boundary: the F_max limits "
        "and "
        "the transition at each mg, with their intervals, over the (mg, F_max) gait map)\n";
  md << "\nThe phase maps: the gait (unstable where at least half a cell's runs fail, else the majority of "
        "its "
        "stable runs), the bounce fraction, the mean p, the failure fraction, and the cost of locomotion. "
        "The cost of transport (results.csv) is the same map times the metric window's length (20 at "
        "t = 100): cost of transport = W / distance, cost of locomotion = (W / window) / distance, so only "
        "one is drawn.\n";
}

/// The paper's supplemental movies beside podia's.
void movies(std::ostringstream& md, const fs::path& dir, const ReproduceArgs& a, const StudyResults& R) {
  md << "\n## Movies\n\n";
  if (a.quick || !a.movies) {
    md << "This report made no movies (no claim needs them); `podia reproduce --movies` (the full study) "
          "writes one for each of the paper's supplemental movies S1-S9.\n";
    return;
  }
  auto movie_of = [&](const std::string& folder) {
    for (const char* f : {"run.mp4", "run.avi"})
      if (fs::exists(dir / "runs" / folder / f)) return "runs/" + folder + "/" + f;
    return std::string("(no movie written)");
  };
  md << "| paper | podia's movie | the run |\n|---|---|---|\n";
  for (const RunStudy& r : run_studies_list())
    if (!r.movie.empty())
      md << "| " << r.movie << " | `" << movie_of(std::string(r.preset)) << "` | preset `" << r.preset
         << "` |\n";
  for (const auto& m : R.robust_movies)
    md << "| " << m.paper << " | `" << movie_of(m.folder) << "` | " << cell(m.what) << " |\n";
  md << "\nThe paper cites S6-S9 together for the bounce's robustness to noise and to the substrate "
        "without saying which is which; podia's order is initial-angle noise, F_max noise, a weak and a "
        "strong wavy substrate. Each is one run: the first run at noise 0.1 of `robust-ic-bounce` / "
        "`robust-fmax-bounce` (its start rebuilt from the sweep's seeded draws; the gait in brackets is "
        "the sweep's own gait and x-displacement for that run, which the movie's run must match), and "
        "the bounce start on wavy ground of amplitude 0.03 and 0.25.\n";
}

}  // namespace

std::string sensitivity_section(const Measurements& base, const std::vector<Variant>& variants,
                                double seconds) {
  std::ostringstream md;
  md << "## What each verdict rests on\n\n"
     << "`podia reproduce --sensitivity`: the quick study run again with one open choice of docs/model.md "
        "changed at a time (each variant's folders under `sensitivity/`), in "
     << num(seconds, 3)
     << " s. A cell names the verdict on random starts, then on the paper's start where the "
        "claim has one. A claim is **robust** when no single change turns an agreement into a difference or "
        "back (bold); a change to or from *inconclusive* (italic) is listed as moving it.\n\n";
  md << "| variant | what changes | seconds |\n|---|---|---|\n";
  for (const Variant& v : variants)
    md << "| `" << v.name << "` | " << cell(v.what) << " | " << num(v.seconds, 3) << " |\n";
  md << "\n| claim | defaults |";
  for (const Variant& v : variants) md << " `" << v.name << "` |";
  md << " rests on |\n|---|---|";
  for (std::size_t i = 0; i < variants.size(); ++i) md << "---|";
  md << "---|\n";
  auto verdicts = [](const analysis::ClaimSpec& c, const Measurements& got) {
    const auto it = got.find(std::string(c.id));
    if (it == got.end()) return std::pair{Verdict::not_run, Verdict::not_run};
    const Verdict p = it->second.paper ? analysis::decide(it->second.paper->e, c.decision) : Verdict::not_run;
    return std::pair{analysis::decide(it->second.e, c.decision), p};
  };
  auto text = [](std::pair<Verdict, Verdict> v) {
    std::string s = std::string(analysis::to_string(v.first));
    if (v.second != Verdict::not_run) s += " / " + std::string(analysis::to_string(v.second));
    return s;
  };
  auto opposite = [](Verdict a, Verdict b) {
    return (a == Verdict::agrees && b == Verdict::differs) || (a == Verdict::differs && b == Verdict::agrees);
  };
  int robust = 0, total = 0;
  for (const analysis::ClaimSpec& c : analysis::claims()) {
    if (!c.why_not.empty()) continue;
    const auto b = verdicts(c, base);
    md << "| `" << c.id << "` | " << text(b) << " |";
    std::string flips, moved_by;
    for (const Variant& v : variants) {
      const auto x = verdicts(c, v.got);
      const bool flip = opposite(b.first, x.first) || opposite(b.second, x.second);
      const bool moved = x != b;
      md << " " << (flip ? "**" + text(x) + "**" : moved ? "*" + text(x) + "*" : text(x)) << " |";
      if (flip)
        flips += (flips.empty() ? "" : ", ") + v.name;
      else if (moved)
        moved_by += (moved_by.empty() ? "" : ", ") + v.name;
    }
    ++total;
    robust += flips.empty();
    md << " " << (flips.empty() ? "robust" : "flipped by " + flips)
       << (moved_by.empty() ? "" : "; moved by " + moved_by) << " |\n";
  }
  md << "\n" << robust << " of " << total << " measured claims are robust to every single change.\n\n";
  return md.str();
}

ReportText write_report(const fs::path& dir, const ReproduceArgs& a, const ReproduceSizes& Z,
                        const StudyResults& R, const Measurements& got, const std::string& beyond,
                        double wall) {
  std::ostringstream md;
  const std::string pct = num(100 * Z.level, 3) + "%";
  preamble(md, a, Z, R, wall);
  md << "## The paper's claims\n\n";
  ReportText out;
  const Counts counts = claims_table(md, analysis::Source::paper, got, pct);
  out.paper = counts.ensemble;
  const auto& c = out.paper;
  const auto& p = counts.paper;
  md << "\n"
     << c[0] << " agree, " << c[1] << " differ, " << c[2] << " inconclusive, " << c[3] << " not run, of "
     << c[0] + c[1] + c[2] + c[3] << " claims (the verdict column: random starts in every cell).\n\n"
     << "On the paper's own protocol (\"In all cases the initial condition is the same as in Fig. 4\": the "
        "preset's one start in every cell of each phase plane, and a boundary search from that one start), "
     << p[0] + p[1] + p[2] + p[3] << " phase-plane claims: " << p[0] << " agree, " << p[1] << " differ, "
     << p[2] << " inconclusive.\n\n"
     << "A verdict **differs** is a finding to report, not an error.\n\n"
     << "## podia's own expectations and generalisations (docs/model.md §5: podia's earlier measurements, "
        "and "
        "questions the paper does not ask; not claims of the paper)\n\n";
  claims_table(md, analysis::Source::podia, got, pct);
  figures(md);
  movies(md, dir, a, R);
  md << "\nEach folder also holds the tables (`results.csv`, `cells.csv`, `sweep.json`, or `trajectory.csv`, "
        "`events.csv`, `run.json`) with the config, seed, version and rule that made them; `starts/` holds "
        "the random starts at F_max = 1 and 1.35, `substrate-bounce-fine/` and `substrate-bounce-long/` the "
        "bounce start on wavy substrates.\n";
  md << "\n" << beyond;
  out.markdown = md.str();
  return out;
}

}  // namespace podia
