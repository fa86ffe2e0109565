# Instances -> lanes -> batches -> chunks -> threads: drivers around the kernels.
#
# Each SIMD width is compiled in its own file with its own flags, and chosen at run time
# (engine.cpp), so one binary runs on AVX2 and AVX-512 machines alike (the x86-64-v3 baseline, top level).
add_library(podia_ensemble simulate.cpp engine.cpp runner_sse2.cpp sweep.cpp distributed.cpp)
add_library(podia::ensemble ALIAS podia_ensemble)
target_include_directories(podia_ensemble PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_ensemble PUBLIC podia::kernels podia::config podia::analysis podia::presets TBB::tbb
                                     PRIVATE podia_warnings)
podia_isa_family(podia_ensemble runner)  # runner_avx2.cpp, runner_avx512.cpp (cmake/podia_isa.cmake)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(podia_ensemble PUBLIC PODIA_HAVE_AVX2=1 PODIA_HAVE_AVX512=1)
endif()
# distributed.cpp is one process without MPI, and master/worker over MPI ranks with it.
if(PODIA_WITH_MPI AND TARGET MPI::MPI_CXX)
  target_link_libraries(podia_ensemble PRIVATE MPI::MPI_CXX)
  set_source_files_properties(distributed.cpp PROPERTIES COMPILE_DEFINITIONS PODIA_HAVE_MPI=1)
endif()
