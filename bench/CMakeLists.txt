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
  set(podia_bench_avx512 "-mavx2;-mfma;-mavx512f;-mavx512cd;-mavx512bw;-mavx512dq;-mavx512vl;-Wno-uninitialized")
  target_sources(podia_bench PRIVATE kernel_avx2.cpp kernel_avx512.cpp fma_avx2.cpp fma_avx512.cpp)
  set_source_files_properties(kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "${podia_bench_avx512}")
  # The FMA probe must fuse x * y + z (xsimd 8.1's avx512 fma is generic): contract=fast here only.
  set_source_files_properties(fma_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast")
  set_source_files_properties(fma_avx512.cpp PROPERTIES COMPILE_OPTIONS "${podia_bench_avx512};-ffp-contract=fast")
  target_compile_definitions(podia_bench PRIVATE PODIA_BENCH_X86=1)
endif()

# Accuracy at equal cost: podia (located / step-end) and the Odeint peer against a converged
# reference, t = 100 statistics of the crawl and bounce presets.
add_executable(podia_accuracy accuracy.cpp)
target_link_libraries(podia_accuracy PRIVATE podia_bench_common podia::ensemble podia_warnings)
