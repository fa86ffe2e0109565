#include "ensemble/engine.hpp"

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <xsimd/xsimd.hpp>

#include "ensemble/chunk_impl.hpp"

namespace podia {
namespace detail {
void chunk_sse2_f64(const ChunkJob&);
void chunk_sse2_f32(const ChunkJob&);
#if PODIA_HAVE_AVX2
void chunk_avx2_f64(const ChunkJob&);
void chunk_avx2_f32(const ChunkJob&);
#endif
#if PODIA_HAVE_AVX512
void chunk_avx512_f64(const ChunkJob&);
void chunk_avx512_f32(const ChunkJob&);
#endif
// The scalar reference path, compiled for the baseline target.
void chunk_scalar_f64(const ChunkJob& job) { run_chunk<double>(job); }
void chunk_scalar_f32(const ChunkJob& job) { run_chunk<float>(job); }
}  // namespace detail

analysis::Failure kernel_failure(double fail_bits) {
  const int bits = int(fail_bits);
  return bits & fail_nonfinite ? analysis::Failure::nonfinite
         : bits & fail_touch   ? analysis::Failure::touch
         : bits & fail_tilt    ? analysis::Failure::tilt
                               : analysis::Failure::none;
}

std::string to_string(Isa isa) {
  switch (isa) {
    case Isa::scalar:
      return "scalar";
    case Isa::sse2:
      return "sse2";
    case Isa::avx2:
      return "avx2";
    case Isa::avx512:
      return "avx512";
  }
  return "?";
}

Isa best_isa() {
  const auto have = xsimd::available_architectures();
#if PODIA_HAVE_AVX512
  if (have.avx512bw) return Isa::avx512;
#endif
#if PODIA_HAVE_AVX2
  if (have.avx2 && have.fma3_avx2) return Isa::avx2;
#endif
  // Only with PODIA_X86_BASELINE empty (plain x86-64): without an FMA unit SSE2 lanes call
  // libm's fma lane by lane (kernels/lane.hpp), slower than one scalar lane calling it.
  // `--isa sse2` still runs them (same results).
  return Isa::scalar;
}

Isa parse_isa(const std::string& name) {
  if (name == "auto") return best_isa();
  for (Isa i : {Isa::scalar, Isa::sse2, Isa::avx2, Isa::avx512})
    if (to_string(i) == name) {
      const auto have = xsimd::available_architectures();
      if ((i == Isa::avx512 && !have.avx512bw) || (i == Isa::avx2 && !have.avx2))
        throw std::invalid_argument("--isa " + name + ": this CPU does not support it");
      chunk_function(i, Precision::f64);  // throws if not compiled in
      return i;
    }
  throw std::invalid_argument("--isa '" + name + "': must be auto, scalar, sse2, avx2 or avx512");
}

int lane_width(Isa isa, Precision p) {
  const int doubles = isa == Isa::scalar ? 1 : isa == Isa::sse2 ? 2 : isa == Isa::avx2 ? 4 : 8;
  return p == Precision::f64 || isa == Isa::scalar ? doubles : 2 * doubles;
}

ChunkFn chunk_function(Isa isa, Precision p) {
  const bool d = p == Precision::f64;
  switch (isa) {
    case Isa::scalar:
      return d ? detail::chunk_scalar_f64 : detail::chunk_scalar_f32;
    case Isa::sse2:
      return d ? detail::chunk_sse2_f64 : detail::chunk_sse2_f32;
#if PODIA_HAVE_AVX2
    case Isa::avx2:
      return d ? detail::chunk_avx2_f64 : detail::chunk_avx2_f32;
#endif
#if PODIA_HAVE_AVX512
    case Isa::avx512:
      return d ? detail::chunk_avx512_f64 : detail::chunk_avx512_f32;
#endif
    default:
      break;
  }
  throw std::invalid_argument("instruction set " + to_string(isa) + " is not compiled into this build");
}

namespace {

/// Everything one thread needs to integrate a chunk, reused across chunks.
struct ChunkWork {
  std::vector<Model> models;
  std::vector<Instance> initial;
  std::vector<int> refine, order;
  std::vector<analysis::RunAccumulator> acc;
  std::vector<double> fail, fail_time, theta;
};

/// Integrates runs with one shared configuration (`ins`: their inputs, `out`: their measures).
void integrate_group(const EngineConfig& cfg, ChunkFn fn, std::vector<RunInput>& ins,
                     const std::vector<analysis::RunMeasures*>& out) {
  const int n = int(ins.size());
  ChunkWork w;
  w.models.resize(std::size_t(n));
  w.initial.resize(std::size_t(n));
  w.refine.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    RunInput& in = ins[std::size_t(i)];
    w.models[std::size_t(i)] = in.model;
    w.initial[std::size_t(i)] = std::move(in.initial);
    w.refine[std::size_t(i)] = in.refine;
    w.acc.emplace_back(cfg.feet, in.model.direction, cfg.windows, cfg.rule.beta_max);
  }
  // Lanes of a batch should share a step length: order by refinement, stably.
  w.order.resize(std::size_t(n));
  std::iota(w.order.begin(), w.order.end(), 0);
  std::stable_sort(w.order.begin(), w.order.end(), [&](int a, int b) { return w.refine[a] < w.refine[b]; });
  w.fail.assign(std::size_t(n), 0.0);
  w.fail_time.assign(std::size_t(n), 0.0);
  w.theta.assign(16 * std::size_t(cfg.feet), 0.0);
  ChunkJob job{&cfg,
               n,
               w.models.data(),
               w.initial.data(),
               w.refine.data(),
               w.order.data(),
               w.acc.data(),
               w.fail.data(),
               w.fail_time.data(),
               w.theta.data()};
  fn(job);
  for (int i = 0; i < n; ++i) {
    const analysis::Failure f = kernel_failure(w.fail[std::size_t(i)]);
    *out[std::size_t(i)] = w.acc[std::size_t(i)].finish(
        f, f == analysis::Failure::none ? std::nan("") : w.fail_time[std::size_t(i)], cfg.rule);
  }
}

/// Integrates a chunk of runs: those sharing a configuration together (usually all of them).
/// A run's result depends on its own configuration only, so the split changes no number.
void integrate_chunk(const EngineConfig& cfg, ChunkFn fn, std::int64_t first, int n,
                     const std::function<RunInput(std::int64_t)>& make, analysis::RunMeasures* out) {
  std::vector<RunInput> ins(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ins[std::size_t(i)] = make(first + i);
  std::vector<const EngineConfig*> groups;  // in order of first appearance
  for (const RunInput& in : ins)
    if (std::find(groups.begin(), groups.end(), in.engine) == groups.end()) groups.push_back(in.engine);
  if (groups.size() == 1) {
    std::vector<analysis::RunMeasures*> where(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) where[std::size_t(i)] = out + i;
    integrate_group(groups[0] ? *groups[0] : cfg, fn, ins, where);
    return;
  }
  for (const EngineConfig* g : groups) {
    std::vector<RunInput> mine;
    std::vector<analysis::RunMeasures*> where;
    for (int i = 0; i < n; ++i)
      if (ins[std::size_t(i)].engine == g) {
        mine.push_back(std::move(ins[std::size_t(i)]));
        where.push_back(out + i);
      }
    integrate_group(g ? *g : cfg, fn, mine, where);
  }
}

}  // namespace

void run_ensemble(const EngineConfig& cfg, const EngineOptions& opt, std::int64_t first, std::int64_t count,
                  const std::function<RunInput(std::int64_t)>& make,
                  const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done) {
  if (count <= 0) return;
  const ChunkFn fn = chunk_function(opt.isa, opt.precision);
  const int chunk = std::max(1, opt.chunk);
  const int threads = std::max(1, opt.threads);
  // A pipeline, not blocks with a barrier: chunks are cut in order, integrated by any free
  // thread, and handed to `done` in order; at most threads x 16 are in flight (memory bound;
  // enough that one slow chunk does not stall the others behind the in-order output).
  struct Piece {
    std::int64_t first;
    int n;
    std::vector<analysis::RunMeasures> out;
  };
  std::int64_t next = first;
  const std::int64_t end = first + count;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_pipeline(std::size_t(threads) * 16,
                           tbb::make_filter<void, std::shared_ptr<Piece>>(
                               tbb::filter_mode::serial_in_order,
                               [&](tbb::flow_control& fc) -> std::shared_ptr<Piece> {
                                 if (next >= end) {
                                   fc.stop();
                                   return nullptr;
                                 }
                                 auto p = std::make_shared<Piece>();
                                 p->first = next;
                                 p->n = int(std::min<std::int64_t>(chunk, end - next));
                                 next += p->n;
                                 return p;
                               }) &
                               tbb::make_filter<std::shared_ptr<Piece>, std::shared_ptr<Piece>>(
                                   tbb::filter_mode::parallel,
                                   [&](std::shared_ptr<Piece> p) {
                                     p->out.resize(std::size_t(p->n));
                                     integrate_chunk(cfg, fn, p->first, p->n, make, p->out.data());
                                     return p;
                                   }) &
                               tbb::make_filter<std::shared_ptr<Piece>, void>(
                                   tbb::filter_mode::serial_in_order,
                                   [&](std::shared_ptr<Piece> p) { done(p->first, p->out); }));
  });
}

}  // namespace podia
