# PODIA_VERSION (what every output records) comes from a header written at build time, not at
# configure time: a rebuild after a commit records that commit (cmake/podia_version.cmake).
find_package(Git QUIET)
set(PODIA_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/podia_version.hpp)
add_custom_target(podia_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PODIA_VERSION_HEADER} -DBASE=${PROJECT_VERSION}
          -DGIT=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/podia_version.cmake
  BYPRODUCTS ${PODIA_VERSION_HEADER}
  COMMENT "podia version stamp"
  VERBATIM)

add_library(podia_files files.cpp)
target_include_directories(podia_files PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_files PUBLIC podia::io PRIVATE podia_warnings)

# The command's code, once, for two executables: `podia` (no MPI: it starts in milliseconds and
# execs podia-mpi when an MPI launcher started it) and `podia-mpi` (the same with MPI).
add_library(podia_cli OBJECT podia.cpp identity.cpp simulate_cmd.cpp sweep_cmd.cpp boundary_cmd.cpp converge_cmd.cpp
                             reproduce_cmd.cpp reproduce_study.cpp reproduce_claims.cpp reproduce_report.cpp reproduce_beyond.cpp stand_cmd.cpp out_folder.cpp)
add_dependencies(podia_cli podia_version)
target_include_directories(podia_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# --backend: podia::backend decides cpu / mpi / cuda (and opens libpodia_cuda.so for cuda)
target_link_libraries(podia_cli PUBLIC podia::driver podia::ensemble podia::presets podia::backend podia::io podia_files
                                       CLI11::CLI11 PRIVATE podia_warnings)
# Images: render/ is the module libpodia_render.so, opened the first time the command draws
# (render_stubs.cpp); the command itself links none of OpenCV's image libraries.
if(TARGET podia::render)
  target_sources(podia_cli PRIVATE render_stubs.cpp)
  target_include_directories(podia_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})  # render/convergence.hpp's cv::Mat
  target_compile_definitions(podia_cli PRIVATE PODIA_HAVE_RENDER=1)
  add_library(podia_render_module MODULE render_module.cpp)
  set_target_properties(podia_render_module PROPERTIES OUTPUT_NAME podia_render LIBRARY_OUTPUT_DIRECTORY ${PODIA_MODULE_BUILD_DIR}
                                                       CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(podia_render_module PRIVATE $<TARGET_PROPERTY:podia::ensemble,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(podia_render_module PRIVATE podia::render podia_warnings)
  target_link_options(podia_render_module PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic -Wl,--no-undefined -Wl,--as-needed)
endif()

# only the libraries a start needs: whatever the static libraries name but nothing calls is dropped
add_executable(podia main.cpp)
target_link_libraries(podia PRIVATE podia_cli)
target_link_options(podia PRIVATE -Wl,--as-needed)
foreach(m podia_cuda_module podia_render_module)  # the modules a run may open, built with the command
  if(TARGET ${m})
    add_dependencies(podia ${m})
  endif()
endforeach()

if(PODIA_WITH_MPI AND TARGET MPI::MPI_CXX)
  # ensemble/'s MPI translation unit again, with MPI: its objects come before
  # libpodia_ensemble.a's, so the linker takes them and never the one-process ones
  add_library(podia_ensemble_mpi OBJECT ${PROJECT_SOURCE_DIR}/ensemble/distributed.cpp)
  target_compile_definitions(podia_ensemble_mpi PRIVATE PODIA_HAVE_MPI=1)
  target_link_libraries(podia_ensemble_mpi PRIVATE podia::ensemble Eigen3::Eigen MPI::MPI_CXX podia_warnings)
  add_executable(podia_mpi main.cpp $<TARGET_OBJECTS:podia_ensemble_mpi>)
  set_target_properties(podia_mpi PROPERTIES OUTPUT_NAME podia-mpi)
  target_link_libraries(podia_mpi PRIVATE podia_cli MPI::MPI_CXX)
  target_link_options(podia_mpi PRIVATE -Wl,--as-needed)
  add_dependencies(podia podia_mpi)  # `mpirun podia` execs it
endif()
