# podia::render — figures and movies made from podia's output files alone (CSV + JSON).
# It depends on nothing else in podia but podia::io (checked, atomic files), so it can draw results written by any build.
add_library(podia_render
  table.cpp
  plot.cpp
  sweep.cpp
  grid_map.cpp
  sweep_figures.cpp
  run_data.cpp
  run_figure.cpp
  movie.cpp
  boundary.cpp
  phase_extras.cpp
  convergence.cpp
  render.cpp)
add_library(podia::render ALIAS podia_render)

# Users write #include "render/render.hpp".
target_include_directories(podia_render PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(podia_render PUBLIC cxx_std_20)
# cv::Mat and nlohmann::json appear in the headers the tests use (grid_map.hpp, sweep.hpp).
target_link_libraries(podia_render PUBLIC ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
if(OpenCV_INCLUDE_DIRS)  # older OpenCV configs put the include path only in this variable
  target_include_directories(podia_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
endif()
target_link_libraries(podia_render PRIVATE podia::io podia_warnings)
