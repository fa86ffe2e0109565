# podia::backend — where a sweep's runs are integrated (cpu, MPI ranks, cuda), chosen in one
# place. The CUDA backend is a module opened at run time (module.cpp: libpodia_cuda.so, built in
# cuda/), so nothing that links podia::backend links libcudart.
add_library(podia_backend backend.cpp module.cpp)
add_library(podia::backend ALIAS podia_backend)
target_include_directories(podia_backend PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_backend PUBLIC podia::ensemble nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
                                    PRIVATE podia_warnings)
# where the modules are, relative to a binary that holds module.cpp (module.hpp says which)
cmake_path(RELATIVE_PATH PODIA_MODULE_INSTALL_DIR BASE_DIRECTORY ${PODIA_PYTHON_INSTALL_DIR}/podia
           OUTPUT_VARIABLE podia_module_from_python)
set_source_files_properties(module.cpp PROPERTIES COMPILE_DEFINITIONS
  "PODIA_MODULE_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\";PODIA_MODULE_FROM_PYTHON=\"${podia_module_from_python}\"")
