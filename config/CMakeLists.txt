# Configuration: TOML tables (presets, files, --set) resolved into checked run settings.
add_library(podia_config keys.cpp run_config.cpp sweep_config.cpp boundary_config.cpp)
add_library(podia::config ALIAS podia_config)
target_include_directories(podia_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_config PUBLIC podia::kernels podia::analysis podia::presets tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                                   podia::io
                                   PRIVATE podia_warnings)
