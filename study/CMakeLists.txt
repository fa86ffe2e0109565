# What a study is, above execution: the boundary search (a [boundary] document's grid, the probe
# scheduler and its line fits), which sees the engine only through a RoundRunner.
add_library(podia_study boundary.cpp)
add_library(podia::study ALIAS podia_study)
target_include_directories(podia_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_study PUBLIC podia::ensemble podia::config podia::analysis
                                  PRIVATE podia_warnings Eigen3::Eigen)
