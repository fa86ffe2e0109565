# What `cmake --install` puts under the prefix, what find_package(podia) finds there, and the
# Debian packages (`cpack -G DEB`) that hold the same files:
#   bin/podia                              the command (no MPI, no OpenCV image libraries, no CUDA)
#   lib/libpodia.so                        the library (podia::podia), include/podia/podia.hpp
#   lib/cmake/podia/podiaConfig.cmake      find_package(podia); target_link_libraries(app podia::podia)
#   lib/python3/dist-packages/podia/       the Python module (Debian's python3 reads it under /usr)
#   lib/podia/libpodia_render.so           images and movies (OpenCV), opened when a command draws
#   share/man/man1/podia.1.gz, share/doc/podia/{copyright,changelog.gz,README.md}
# and in packages of their own, which the base package does not need:
#   bin/podia-mpi                          podia-mpi: the command with MPI (`mpirun podia` execs it)
#   lib/podia/libpodia_cuda.so             podia-cuda: the CUDA backend (`--backend cuda`), libcudart
include(CMakePackageConfigHelpers)
set(PODIA_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/podia)

install(TARGETS podia RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT podia)
install(TARGETS podia_lib EXPORT podiaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT podia
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/api/include/podia DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT podia)
if(TARGET podia_render_module)
  install(TARGETS podia_render_module LIBRARY DESTINATION ${PODIA_MODULE_INSTALL_DIR} COMPONENT podia)
endif()
if(TARGET podia_mpi)
  install(TARGETS podia_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT mpi)
endif()
if(PODIA_HAVE_CUDA_DEVICE)  # without nvcc the module could only say so: leave it out
  install(TARGETS podia_cuda_module LIBRARY DESTINATION ${PODIA_MODULE_INSTALL_DIR} COMPONENT cuda)
endif()
set(PODIA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/podia)
install(EXPORT podiaTargets NAMESPACE podia:: DESTINATION ${PODIA_CMAKE_DIR} COMPONENT podia)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/podiaConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/podiaConfig.cmake INSTALL_DESTINATION ${PODIA_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/podiaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/podiaConfig.cmake ${PROJECT_BINARY_DIR}/podiaConfigVersion.cmake
        DESTINATION ${PODIA_CMAKE_DIR} COMPONENT podia)

# The man page, from `podia --help` (help2man, where installed), and /usr/share/doc/podia.
find_program(PODIA_HELP2MAN help2man)
find_program(PODIA_GZIP gzip)
if(PODIA_GZIP)
  set(podia_doc_out ${PROJECT_BINARY_DIR}/doc/changelog.gz)
  add_custom_command(OUTPUT ${podia_doc_out}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/doc
                     COMMAND sh -c "'${PODIA_GZIP}' -9n -c '${PROJECT_SOURCE_DIR}/CHANGELOG.md' > '${podia_doc_out}'"
                     DEPENDS ${PROJECT_SOURCE_DIR}/CHANGELOG.md VERBATIM)
  if(PODIA_HELP2MAN)
    set(podia_man ${PROJECT_BINARY_DIR}/doc/podia.1)
    add_custom_command(OUTPUT ${podia_man}.gz
                       # run as `podia` found on PATH, so its usage lines say "podia", not the build's path
                       COMMAND ${CMAKE_COMMAND} -E env "PATH=$<TARGET_FILE_DIR:podia>:/usr/bin:/bin"
                               ${PODIA_HELP2MAN} --locale=C.UTF-8 --no-info --no-discard-stderr --version-string=${PROJECT_VERSION}
                               "--name=ensemble simulator of sea-star locomotion" --section=1 -o ${podia_man} podia
                       COMMAND ${PODIA_GZIP} -9nf ${podia_man}
                       DEPENDS podia VERBATIM)
    list(APPEND podia_doc_out ${podia_man}.gz)
    install(FILES ${podia_man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT podia)
  else()
    message(STATUS "podia: help2man not found; no man page (apt-get install help2man)")
  endif()
  add_custom_target(podia_doc ALL DEPENDS ${podia_doc_out})
  install(FILES ${PROJECT_BINARY_DIR}/doc/changelog.gz DESTINATION ${PODIA_DOC_DIR} COMPONENT podia)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/packaging/copyright ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${PODIA_DOC_DIR}
        COMPONENT podia)

# cpack -G DEB: podia (the command, library, Python module, render module), podia-mpi and
# podia-cuda. Depends come from dpkg-shlibdeps over each package's binaries (so they are right
# by construction); the Python packages and podia's own are named here.
set(CPACK_PACKAGE_NAME podia)
set(CPACK_PACKAGE_VENDOR "podia")
set(CPACK_PACKAGE_CONTACT "podia developers <podia@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "ensemble simulator of sea-star locomotion (command, C++ library, Python module)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL podia)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
set(CPACK_DEBIAN_PODIA_PACKAGE_NAME podia)
set(CPACK_DEBIAN_PODIA_DESCRIPTION "ensemble simulator of sea-star locomotion
 The command podia, the C++ library libpodia and, where built, the Python module podia.
 MPI (podia-mpi) and the CUDA backend (podia-cuda) are packages of their own.")
if(TARGET podia_python)
  set(CPACK_DEBIAN_PODIA_PACKAGE_DEPENDS "python3 (>= 3.11), python3-numpy, python3-pandas")
  set(CPACK_DEBIAN_PODIA_PACKAGE_RECOMMENDS "python3-matplotlib")
  set(CPACK_DEBIAN_PODIA_PACKAGE_SUGGESTS "python3-xarray")
endif()
set(PODIA_PACKAGE_PYTHON_DIR ${CPACK_PACKAGING_INSTALL_PREFIX}/${PODIA_PYTHON_INSTALL_DIR})
configure_file(${PROJECT_SOURCE_DIR}/packaging/prerm.in ${PROJECT_BINARY_DIR}/packaging/prerm @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(CPACK_DEBIAN_PODIA_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/packaging/prerm)
if(TARGET podia_mpi)
  list(APPEND CPACK_COMPONENTS_ALL mpi)
  set(CPACK_DEBIAN_MPI_PACKAGE_NAME podia-mpi)
  set(CPACK_DEBIAN_MPI_PACKAGE_DEPENDS "podia (= ${PROJECT_VERSION})")
  set(CPACK_DEBIAN_MPI_PACKAGE_RECOMMENDS "openmpi-bin")
  set(CPACK_DEBIAN_MPI_DESCRIPTION "podia sweeps across MPI ranks
 podia-mpi is podia with Open MPI; `mpirun podia sweep ...` runs it.")
endif()
if(PODIA_HAVE_CUDA_DEVICE)
  list(APPEND CPACK_COMPONENTS_ALL cuda)
  set(CPACK_DEBIAN_CUDA_PACKAGE_NAME podia-cuda)
  set(CPACK_DEBIAN_CUDA_PACKAGE_DEPENDS "podia (= ${PROJECT_VERSION})")
  # libcudart.so.13 comes from NVIDIA's CUDA toolkit, which no Debian package provides
  set(CPACK_DEBIAN_CUDA_PACKAGE_SHLIBDEPS OFF)
  set(CPACK_DEBIAN_CUDA_DESCRIPTION "podia's CUDA backend (--backend cuda)
 libpodia_cuda.so, opened by podia at run time. It needs the CUDA 13 runtime
 (libcudart.so.13, NVIDIA's CUDA toolkit) on the loader's path and a GPU.")
endif()
include(CPack)
