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

add_executable(podia podia.cpp identity.cpp simulate_cmd.cpp sweep_cmd.cpp boundary_cmd.cpp converge_cmd.cpp reproduce_cmd.cpp reproduce_study.cpp reproduce_claims.cpp reproduce_report.cpp reproduce_beyond.cpp stand_cmd.cpp
                     out_folder.cpp)
add_dependencies(podia podia_version)
target_include_directories(podia PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# --backend: podia::backend decides cpu / mpi / cuda (and links podia::cuda where it was built)
target_link_libraries(podia PRIVATE podia::driver podia::ensemble podia::presets podia::backend podia::io podia_files CLI11::CLI11
                                    podia_warnings)
if(TARGET podia::render)
  target_link_libraries(podia PRIVATE podia::render)
  target_compile_definitions(podia PRIVATE PODIA_HAVE_RENDER=1)
endif()
