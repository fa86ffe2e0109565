cmake_minimum_required(VERSION 3.25)
project(podia VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PODIA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PODIA_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(PODIA_NATIVE "Tune everything to this CPU (-march=native)" OFF)
option(PODIA_SANITIZE "Address and undefined-behaviour sanitizers" OFF)
# The Python module (python/) is optional: without Python 3 and pybind11 podia configures and
# builds as before, with no module.
option(PODIA_WITH_PYTHON "Build the Python module `podia` when Python 3 and pybind11 are found" ON)
# Every library goes into the shared libpodia (podia::podia) and the Python module.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(xsimd REQUIRED)
# Debian's xsimd 8.1 config names an xtl target that is not installed.
set_property(TARGET xsimd PROPERTY INTERFACE_LINK_LIBRARIES "")
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)

# No fused multiply-add unless written (lane::fma): the SIMD lanes stay bit-identical to the scalar path.
add_compile_options(-ffp-contract=off)
# The x86-64 baseline is x86-64-v3 (AVX2, FMA: every x86-64 CPU since about 2015). Then
# kernels/lane.hpp's fma is one instruction on every lane type, the scalar reference included;
# AVX-512 is still chosen at run time (ensemble/engine.cpp). An empty value builds for plain
# x86-64, where scalar fma is libm's (correctly rounded: same results, slower).
set(PODIA_X86_BASELINE "x86-64-v3" CACHE STRING "-march for the x86-64 baseline (empty: the compiler's default)")
if(PODIA_NATIVE)
  add_compile_options(-march=native)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND PODIA_X86_BASELINE)
  add_compile_options(-march=${PODIA_X86_BASELINE})
endif()
if(PODIA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings everywhere; GCC 12 warns spuriously inside xsimd's avx512 headers.
add_library(podia_warnings INTERFACE)
target_compile_options(podia_warnings INTERFACE -Wall -Wextra -Wno-maybe-uninitialized)

include(cmake/podia_isa.cmake)  # the per-ISA flags, once, and podia_isa_family

add_subdirectory(io)
add_subdirectory(kernels)
add_subdirectory(config)
add_subdirectory(presets)
add_subdirectory(analysis)
add_subdirectory(ensemble)
# MPI is optional: without it `podia sweep` runs in one process, as before. It is found after
# ensemble/, so podia::ensemble (hence libpodia, the Python module and `podia`) is the one-process
# build; apps/ builds `podia-mpi`, the command with ensemble/'s MPI translation units.
option(PODIA_WITH_MPI "Build podia-mpi, which spreads podia sweep across MPI ranks (mpirun, srun), when MPI is found" ON)
if(PODIA_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "podia: MPI not found, sweeps run in one process (PODIA_WITH_MPI has no effect)")
  endif()
endif()

# The CUDA backend (cuda/, podia::cuda). Its host half (the driver and the host emulator of the
# GPU's math) builds everywhere, so CPU-only CI runs tests/cuda; only the kernel translation unit
# needs nvcc, and is added where check_language(CUDA) finds one (GPU present or not).
option(PODIA_WITH_CUDA "Build the CUDA device code when a CUDA compiler is found" ON)
set(PODIA_HAVE_CUDA_DEVICE OFF)
if(PODIA_WITH_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 80 90)
    endif()
    enable_language(CUDA)
    set(PODIA_HAVE_CUDA_DEVICE ON)
  else()
    message(STATUS "podia: no CUDA compiler found; the CUDA backend has its host emulator only")
  endif()
endif()
# The optional parts that link large libraries are modules opened at run time (backend/module.hpp):
# libpodia_cuda.so (cuda/) and libpodia_render.so (render/, through apps/). The build tree keeps
# them where an installed tree does, relative to the binaries: <libdir>/podia.
set(PODIA_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/podia)
set(PODIA_MODULE_BUILD_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/podia)
# where `cmake --install` puts the Python module: Debian's python3 reads <prefix>/lib/python3/dist-packages
set(PODIA_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "the module's folder under the prefix")
add_subdirectory(cuda)
add_subdirectory(backend)  # cpu / mpi / cuda behind one interface: after cuda/, which it links
add_subdirectory(study)    # what a study is (the boundary search): above execution, below the driver
add_subdirectory(api)      # the one driver (podia::driver) and the public library (podia::podia)
if(PODIA_WITH_PYTHON)
  # Debian's interpreter has the python3-* packages; a pyenv python3 earlier on PATH may not
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "podia: Python 3 or pybind11 not found; building without the Python module")
  endif()
endif()
option(PODIA_WITH_RENDER "Build render/ (OpenCV images and movies)" ON)
if(PODIA_WITH_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(apps)

include(cmake/install.cmake)  # cmake --install, find_package(podia), cpack -G DEB

if(PODIA_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PODIA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
