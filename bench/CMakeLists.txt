# podia_bench (Google Benchmark) and podia_accuracy: see BENCHMARKS.md.
#
# The kernel benchmarks are compiled once per instruction set, each file with its own flags
# (as ensemble/ does for runner_avx2.cpp / runner_avx512.cpp); main() registers only what the
# CPU runs, so the binary starts on an AVX2-only machine.
add_library(podia_bench_common STATIC bench_common.cpp)
target_include_directories(podia_bench_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_bench_common PUBLIC podia::ensemble podia::config PRIVATE podia_warnings)

add_executable(podia_bench bench_main.cpp kernel_scalar.cpp kernel_sse2.cpp)
target_link_libraries(podia_bench PRIVATE podia_bench_common podia::ensemble benchmark::benchmark podia_warnings)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  podia_isa_family(podia_bench kernel)
  # The FMA probe must fuse x * y + z (xsimd 8.1's avx512 fma is generic): contract=fast here only.
  podia_isa_family(podia_bench fma -ffp-contract=fast)
  target_compile_definitions(podia_bench PRIVATE PODIA_BENCH_X86=1)
endif()

# Accuracy at equal cost: podia (located / step-end) and the Odeint peer against a converged
# reference, t = 100 statistics of the crawl and bounce presets.
add_executable(podia_accuracy accuracy.cpp)
target_link_libraries(podia_accuracy PRIVATE podia_bench_common podia::ensemble podia_warnings)
