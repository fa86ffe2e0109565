# What `cmake --install` puts under the prefix, what find_package(podia) finds there, and the
# Debian package (`cpack -G DEB`) that holds the same files:
#   bin/podia                              the command
#   lib/libpodia.so                        the library (podia::podia), include/podia/podia.hpp
#   lib/cmake/podia/podiaConfig.cmake      find_package(podia); target_link_libraries(app podia::podia)
#   lib/python3/dist-packages/podia/       the Python module (Debian's python3 reads it under /usr)
include(CMakePackageConfigHelpers)

install(TARGETS podia RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS podia_lib EXPORT podiaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/api/include/podia DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(PODIA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/podia)
install(EXPORT podiaTargets NAMESPACE podia:: DESTINATION ${PODIA_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/podiaConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/podiaConfig.cmake INSTALL_DESTINATION ${PODIA_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/podiaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/podiaConfig.cmake ${PROJECT_BINARY_DIR}/podiaConfigVersion.cmake
        DESTINATION ${PODIA_CMAKE_DIR})

# cpack -G DEB: one package, everything above under /usr; the shared libraries' packages are
# found by dpkg-shlibdeps, the Python ones are named here.
set(CPACK_PACKAGE_NAME podia)
set(CPACK_PACKAGE_VENDOR "podia")
set(CPACK_PACKAGE_CONTACT "podia developers <podia@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "ensemble simulator of sea-star locomotion (command, C++ library, Python module)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(TARGET podia_python)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3 (>= 3.11), python3-numpy, python3-pandas")
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib")
endif()
include(CPack)
