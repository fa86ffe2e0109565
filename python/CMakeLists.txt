# The Python module `podia`: podia/*.py over the compiled podia._podia (module.cpp, over the
# public C++ API). The build tree's python/ folder is importable as it is:
#   PYTHONPATH=build/python /usr/bin/python3 -c "import podia"
pybind11_add_module(podia_python MODULE module.cpp ${PROJECT_SOURCE_DIR}/api/podia.cpp)
set_target_properties(podia_python PROPERTIES OUTPUT_NAME _podia LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/podia)
target_include_directories(podia_python PRIVATE ${PROJECT_SOURCE_DIR}/api/include ${PROJECT_BINARY_DIR}/apps/generated)
target_link_libraries(podia_python PRIVATE podia::driver podia_warnings)

# the pure-Python half, copied beside the compiled one
set(PODIA_PY_SOURCES podia/__init__.py podia/plot.py podia/__init__.pyi podia/plot.pyi podia/py.typed)
set(PODIA_PY_OUT)
foreach(f ${PODIA_PY_SOURCES})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f} VERBATIM)
  list(APPEND PODIA_PY_OUT ${CMAKE_CURRENT_BINARY_DIR}/${f})
endforeach()
add_custom_target(podia_python_files ALL DEPENDS ${PODIA_PY_OUT})
add_dependencies(podia_python podia_python_files)

install(TARGETS podia_python LIBRARY DESTINATION ${PODIA_PYTHON_INSTALL_DIR}/podia COMPONENT podia)
install(FILES ${PODIA_PY_SOURCES} DESTINATION ${PODIA_PYTHON_INSTALL_DIR}/podia COMPONENT podia)
