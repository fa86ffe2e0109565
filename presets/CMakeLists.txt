add_library(podia_presets presets.cpp)
add_library(podia::presets ALIAS podia_presets)
target_include_directories(podia_presets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_presets PRIVATE podia_warnings)
