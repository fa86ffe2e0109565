# podia::backend — where a sweep's runs are integrated (cpu, MPI ranks, cuda), chosen in one
# place. The only file in podia that asks whether the CUDA backend was built.
add_library(podia_backend backend.cpp)
add_library(podia::backend ALIAS podia_backend)
target_include_directories(podia_backend PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_backend PUBLIC podia::ensemble nlohmann_json::nlohmann_json PRIVATE podia_warnings)
if(TARGET podia::cuda)
  target_link_libraries(podia_backend PRIVATE podia::cuda)
endif()
