# podia_driver: the one driver of a sweep and of a run in memory (driver.hpp), which the
# commands (apps/), the public library and the Python module all call.
add_library(podia_driver driver.cpp measures.cpp)
add_library(podia::driver ALIAS podia_driver)
add_dependencies(podia_driver podia_version)  # podia_version.hpp (apps/CMakeLists.txt)
target_include_directories(podia_driver PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_BINARY_DIR}/apps/generated)
target_link_libraries(podia_driver PUBLIC podia::ensemble podia::study podia::backend podia::config podia::analysis podia::tables
                                   PRIVATE podia_warnings)

# podia::podia: the public library, <podia/podia.hpp> (plain types only). Shared, with every
# internal library linked in privately, so a consumer links one library and needs no other
# package's CMake config.
add_library(podia_lib SHARED podia.cpp)
add_library(podia::podia ALIAS podia_lib)
set_target_properties(podia_lib PROPERTIES OUTPUT_NAME podia EXPORT_NAME podia VERSION ${PROJECT_VERSION}
                                           SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(podia_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                     PRIVATE ${PROJECT_BINARY_DIR}/apps/generated)
target_compile_features(podia_lib PUBLIC cxx_std_20)
target_link_libraries(podia_lib PRIVATE podia::driver podia_warnings)
