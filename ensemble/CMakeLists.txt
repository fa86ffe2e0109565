# Instances -> lanes -> batches -> threads: drivers around the kernels.
add_library(podia_ensemble simulate.cpp)
add_library(podia::ensemble ALIAS podia_ensemble)
target_include_directories(podia_ensemble PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_ensemble PUBLIC podia::kernels podia::config TBB::tbb PRIVATE podia_warnings)
