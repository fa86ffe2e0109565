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

# The command line is a library (podia_main, apps/cli.hpp) with `main` beside it (apps/main.cpp),
# so the fuzz test (tests/fuzz/) can run it in forked children without loading a process each time.
add_library(podia_cli STATIC podia.cpp identity.cpp simulate_cmd.cpp sweep_cmd.cpp boundary_cmd.cpp converge_cmd.cpp
                             reproduce_cmd.cpp reproduce_study.cpp reproduce_claims.cpp reproduce_report.cpp reproduce_beyond.cpp stand_cmd.cpp out_folder.cpp)
add_dependencies(podia_cli podia_version)
target_include_directories(podia_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# --backend: podia::backend decides cpu / mpi / cuda (and links podia::cuda where it was built)
target_link_libraries(podia_cli PUBLIC podia::driver podia::ensemble podia::presets podia::backend podia::io podia_files
                                       CLI11::CLI11 PRIVATE podia_warnings)
if(TARGET podia::render)
  target_link_libraries(podia_cli PUBLIC podia::render)
  target_compile_definitions(podia_cli PRIVATE PODIA_HAVE_RENDER=1)
endif()
add_executable(podia main.cpp)
target_link_libraries(podia PRIVATE podia_cli podia_warnings)
