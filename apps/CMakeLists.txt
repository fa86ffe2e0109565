find_package(Git QUIET)
set(PODIA_GIT_REV "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE PODIA_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
set(PODIA_VERSION_STRING "${PROJECT_VERSION}")
if(PODIA_GIT_REV)
  set(PODIA_VERSION_STRING "${PROJECT_VERSION}+g${PODIA_GIT_REV}")
endif()

add_library(podia_files files.cpp)
target_include_directories(podia_files PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_files PRIVATE podia_warnings)

add_executable(podia podia.cpp)
target_compile_definitions(podia PRIVATE PODIA_VERSION="${PODIA_VERSION_STRING}")
target_link_libraries(podia PRIVATE podia::ensemble podia::presets podia_files CLI11::CLI11 podia_warnings)
