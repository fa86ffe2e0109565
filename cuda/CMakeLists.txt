# podia::cuda — the ensemble engine on one GPU (one thread a run, T = double).
#
# Host C++ everywhere: the driver (backend.cpp), the finish (finish.cpp) and the host emulator,
# which compiles the kernel header cuda/thread_run.hpp for the CPU, so CPU-only CI runs the GPU's
# math. The one CUDA translation unit (device.cu: the kernel and the runtime calls) is added
# only where the top level found nvcc (PODIA_HAVE_CUDA_DEVICE); without it no_device.cpp says
# "built without a CUDA compiler" and Executor::host still works.

if(PODIA_HAVE_CUDA_DEVICE)
  # The top level's add_compile_options are GCC flags (-ffp-contract=off, -march=native, ...):
  # give them to CXX as they are and to nvcc's host compiler through -Xcompiler.
  get_directory_property(podia_cuda_dir_opts COMPILE_OPTIONS)
  set(podia_cuda_wrapped_opts "")
  foreach(opt IN LISTS podia_cuda_dir_opts)
    list(APPEND podia_cuda_wrapped_opts "$<$<COMPILE_LANGUAGE:CXX>:${opt}>" "$<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=${opt}>")
  endforeach()
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${podia_cuda_wrapped_opts}")

  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES OR CMAKE_CUDA_ARCHITECTURES STREQUAL "52")
    set(CMAKE_CUDA_ARCHITECTURES 80 90)  # A100, H100 (sm_70 and older are gone in CUDA 13)
  endif()
  find_package(CUDAToolkit REQUIRED)
  # CMake 3.25 knows no C++20 flag for nvcc, yet podia::kernels asks for cxx_std_20 (which CUDA
  # sources inherit): name the flag, as newer CMake does.
  if(NOT DEFINED CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
    list(APPEND CMAKE_CUDA_COMPILE_FEATURES cuda_std_20)
  endif()
  option(PODIA_CUDA_FMAD "Let nvcc fuse multiply-adds in device code (faster; results then differ from the CPU's in the last bits)" OFF)
  set(podia_cuda_device_src device.cu)
else()
  set(podia_cuda_device_src no_device.cpp)
endif()

add_library(podia_cuda backend.cpp finish.cpp ${podia_cuda_device_src})
add_library(podia::cuda ALIAS podia_cuda)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH podia_cuda_root)
target_include_directories(podia_cuda PUBLIC ${podia_cuda_root})
target_link_libraries(podia_cuda PUBLIC podia::ensemble podia::analysis podia::kernels PRIVATE TBB::tbb)
target_compile_options(podia_cuda PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wno-maybe-uninitialized>)
# PODIA_HAVE_CUDA: the backend's interface is there (cuda_available() says whether a GPU is).
target_compile_definitions(podia_cuda PUBLIC PODIA_HAVE_CUDA=1)

if(PODIA_HAVE_CUDA_DEVICE)
  target_link_libraries(podia_cuda PRIVATE CUDA::cudart)
  set_target_properties(podia_cuda PROPERTIES CUDA_ARCHITECTURES "${CMAKE_CUDA_ARCHITECTURES}"
                                              POSITION_INDEPENDENT_CODE ON)
  # CMake 3.25 drops CUDA_STANDARD 20 for nvcc: say it directly. No fused multiply-add unless
  # asked for: the device then rounds exactly like the CPU build (-ffp-contract=off).
  set(podia_cuda_fmad false)
  if(PODIA_CUDA_FMAD)
    set(podia_cuda_fmad true)
  endif()
  target_compile_options(podia_cuda PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:-std=c++20 --expt-relaxed-constexpr --fmad=${podia_cuda_fmad} -Xcompiler=-ffp-contract=off>)
  target_compile_definitions(podia_cuda PUBLIC PODIA_HAVE_CUDA_DEVICE=1)

  # The GPU benchmark bench/gpu_check.sh runs (throughput 1e3..1e6 instances, a timed sweep).
  add_executable(podia_cuda_bench gpu_bench.cpp)
  target_link_libraries(podia_cuda_bench PRIVATE podia::cuda podia::presets podia::config)
  target_compile_options(podia_cuda_bench PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
endif()

# libpodia_cuda.so: the backend as a module that backend/backend.cpp opens at run time, so only
# it links libcudart (module.cpp's podia_cuda_entry is its one exported symbol; podia's own
# libraries are linked in whole and kept private to it).
add_library(podia_cuda_module MODULE module.cpp)
set_target_properties(podia_cuda_module PROPERTIES OUTPUT_NAME podia_cuda LIBRARY_OUTPUT_DIRECTORY ${PODIA_MODULE_BUILD_DIR}
                                                   CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(podia_cuda_module PRIVATE podia::cuda)
target_link_options(podia_cuda_module PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic -Wl,--no-undefined)
target_compile_options(podia_cuda_module PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
