# podia::analysis — measures of a run (docs/model.md §4) and of a phase diagram, on plain doubles.
foreach(dep IN ITEMS opencv_core Eigen3::Eigen nlohmann_json::nlohmann_json)
  if(NOT TARGET ${dep})
    set(podia_analysis_missing_deps ON)
  endif()
endforeach()
if(podia_analysis_missing_deps)  # standalone use; the top level normally finds them
  if(NOT TARGET opencv_core)
    find_package(OpenCV REQUIRED COMPONENTS core)
  endif()
  if(NOT TARGET Eigen3::Eigen)
    find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  endif()
  if(NOT TARGET nlohmann_json::nlohmann_json)
    find_package(nlohmann_json REQUIRED)
  endif()
endif()

add_library(podia_analysis
  order.cpp
  spectrum.cpp
  rule.cpp
  run_measures.cpp
  cells.cpp
  stats.cpp
  claims.cpp)
add_library(podia::analysis ALIAS podia_analysis)

# Users write #include "analysis/order.hpp" and "kernels/event_kind.hpp".
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH podia_analysis_root)
target_include_directories(podia_analysis PUBLIC ${podia_analysis_root})
target_compile_features(podia_analysis PUBLIC cxx_std_20)
# nlohmann appears in the public headers; OpenCV (spectrum) and Eigen (fits) do not.
# The per-run reducer (run_totals.hpp, order.hpp) is PODIA_HD code over kernels/ views.
target_link_libraries(podia_analysis
  PUBLIC nlohmann_json::nlohmann_json podia::kernels
  PRIVATE opencv_core Eigen3::Eigen)
if(OpenCV_INCLUDE_DIRS)  # older OpenCV configs put the include path only in this variable
  target_include_directories(podia_analysis SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
if(TARGET podia_warnings)
  target_link_libraries(podia_analysis PRIVATE podia_warnings)
endif()
