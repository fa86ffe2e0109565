#include "apps/stand_cmd.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/files.hpp"
#include "apps/out_folder.hpp"
#include "config/run_config.hpp"
#include "kernels/standing_foot.hpp"
#include "podia_version.hpp"

namespace podia {

int run_stand(const StandArgs& a, StandOutcome* outcome) {
  check_out(a.out);
  auto positive = [](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v)) throw ConfigError(std::string("--") + key + ": must be > 0");
  };
  positive(a.mg, "mg");
  positive(a.gamma, "gamma");
  positive(a.t_end, "t-end");
  positive(a.dt, "dt");
  positive(a.sample_dt, "sample-dt");
  if (!(a.fmax >= 0) || !std::isfinite(a.fmax)) throw ConfigError("--fmax: must be >= 0");
  if (a.t_end / a.dt > 1e8) throw ConfigError("--dt: t_end / dt over 1e8 steps");
  const std::filesystem::path dir(a.out);
  std::filesystem::create_directories(dir);
  const auto lock = claim_out(dir);

  standing::Params<double> p;
  p.mg = a.mg;
  p.gamma = a.gamma;
  p.f_max = a.fmax;
  standing::State<double> s;
  s.l = p.l_min;
  std::vector<standing::Switch<double>> sw;
  std::vector<standing::State<double>> trace;
  const int every = std::max(1, int(std::lround(a.sample_dt / a.dt)));
  const standing::State<double> end = standing::integrate(p, s, a.t_end, a.dt, sw, &trace, every);
  const auto cyc = standing::cycles(sw);

  StandOutcome o;
  o.mg = a.mg;
  o.gamma = a.gamma;
  o.fmax = a.fmax;
  for (const auto& c : cyc) o.cycles.push_back({c.start, c.extension, c.contraction});
  if (cyc.empty()) {
    char b[200];
    if (a.mg >= p.k_p * (p.l_o - p.l_min))
      std::snprintf(b, sizeof b, "mg = %g >= k_p (l_o - l_min) = %g: the foot never leaves l_min", a.mg,
                    p.k_p * (p.l_o - p.l_min));
    else
      std::snprintf(b, sizeof b, "the foot stalls at l = %.4f (%s), short of the switch point", end.l,
                    end.push ? "pushing" : "pulling");
    o.note = b;
  }

  OutputSet files{dir};
  auto& tr = files.open("trace.csv");
  tr << "t,l,v,mode,fa\n";
  char b[160];
  for (const auto& x : trace) {
    std::snprintf(b, sizeof b, "%.17g,%.17g,%.17g,%s,%.17g\n", x.t, x.l, x.v, x.push ? "push" : "pull",
                  p.f_max * standing::phi(p, x.l, x.push));
    tr << b;
  }
  auto& cf = files.open("cycles.csv");
  cf << "cycle,start,extension,contraction\n";
  for (std::size_t i = 0; i < o.cycles.size(); ++i) {
    std::snprintf(b, sizeof b, "%zu,%.17g,%.17g,%.17g\n", i, o.cycles[i].start, o.cycles[i].extension,
                  o.cycles[i].contraction);
    cf << b;
  }
  nlohmann::json j = {
      {"podia_version", PODIA_VERSION},
      {"model", "standing foot (docs/model.md §7): mu l'' + c_d l' + k_p (l - l_o) = F_a - mg"},
      {"mg", a.mg},
      {"gamma", a.gamma},
      {"mu", p.mu()},
      {"fmax", a.fmax},
      {"l_min", p.l_min},
      {"l_max", p.l_max},
      {"l_o", p.l_o},
      {"l_c", p.l_c},
      {"k_p", p.k_p},
      {"c_d", p.c_d},
      {"t_end", a.t_end},
      {"dt", a.dt},
      {"switches", sw.size()},
      {"note", o.note}};
  for (const auto& c : o.cycles)
    j["cycles"].push_back({{"start", c.start}, {"extension", c.extension}, {"contraction", c.contraction}});
  files.open("stand.json") << j.dump(2) << "\n";
  files.commit();
  if (!a.quiet) {
    if (o.cycles.empty())
      std::printf("podia stand: no complete cycle: %s -> %s\n", o.note.c_str(), a.out.c_str());
    else
      std::printf("podia stand: %zu cycles; last: extension %.6g, contraction %.6g -> %s\n", o.cycles.size(),
                  o.cycles.back().extension, o.cycles.back().contraction, a.out.c_str());
  }
  if (outcome) *outcome = std::move(o);
  return 0;
}

}  // namespace podia
