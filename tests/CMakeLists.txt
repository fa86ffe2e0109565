include(GoogleTest)
# One test executable per source folder; tests/X/foo_test.cpp mirrors X/foo.hpp.
function(podia_test_folder folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  set(target podia_${folder}_test)
  add_executable(${target} ${srcs})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main podia_warnings)
  target_compile_definitions(${target} PRIVATE PODIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               PODIA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endfunction()

podia_test_folder(kernels podia::kernels podia::presets)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")  # the AVX-512 lane checks, run where the CPU has it
  podia_isa_file(podia_kernels_test kernels/lane_avx512.cpp avx512)
  target_compile_definitions(podia_kernels_test PRIVATE PODIA_TEST_AVX512=1)
endif()
podia_test_folder(io podia::io podia::tables podia::ensemble podia::presets)
podia_test_folder(backend podia::backend podia::presets)
target_compile_definitions(podia_backend_test PRIVATE PODIA_MODULE_BUILD_DIR="${PODIA_MODULE_BUILD_DIR}")
if(TARGET podia_render_module)
  add_dependencies(podia_backend_test podia_render_module)
endif()
podia_test_folder(analysis podia::analysis)
podia_test_folder(ensemble podia::ensemble podia::presets podia::analysis)
podia_test_folder(study podia::study podia::presets)
podia_test_folder(apps podia::kernels podia::analysis podia::presets)
podia_test_folder(config podia::config podia::presets)
if(TARGET podia::render)
  podia_test_folder(render podia::render)
endif()
if(TARGET podia_apps_test)
  add_dependencies(podia_apps_test podia)
  if(TARGET podia::render)
    target_compile_definitions(podia_apps_test PRIVATE PODIA_HAVE_RENDER=1)
  endif()
endif()
# Every build: the CUDA backend's host emulator runs the GPU's math on the CPU (GPU-only cases skip).
podia_test_folder(cuda podia::cuda podia::ensemble podia::presets podia::analysis)
if(PODIA_WITH_MPI AND TARGET MPI::MPI_CXX)
  add_subdirectory(mpi)
endif()

# The Python module (pytest, against the command), its examples, and the installed tree:
# a consumer project (examples/) built against `cmake --install`, and the .deb.
if(TARGET podia_python)
  set(PODIA_PY_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PODIA_EXE=$<TARGET_FILE:podia>" "MPLBACKEND=Agg")
  add_test(NAME python.podia COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  # the examples must exit 0 and print what they made (run_expect.py checks both: CTest's
  # PASS_REGULAR_EXPRESSION alone would ignore the exit code)
  set(PODIA_EXPECT ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.py)
  add_test(NAME examples.crawl_bounce COMMAND ${PODIA_EXPECT} "crawl: .*bounce: .*crawl_bounce.pdf" --
                                              ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/crawl_bounce.py
                                              --t-end 10 --out ${CMAKE_CURRENT_BINARY_DIR}/examples/crawl_bounce)
  add_test(NAME examples.phase_map COMMAND ${PODIA_EXPECT} "12 runs.*phase_gait.png.*phase_bounce.svg" --
                                           ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/phase_map.py
                                           --mg 2 --fmax 3 --states 2 --t-end 8 --out ${CMAKE_CURRENT_BINARY_DIR}/examples/phase_map)
  set_tests_properties(python.podia examples.crawl_bounce examples.phase_map PROPERTIES ENVIRONMENT "${PODIA_PY_ENV}")
endif()
# (not in a sanitizer build: the installed libpodia would need the sanitizers' runtime in every consumer)
if(NOT PODIA_SANITIZE)
add_test(NAME install.consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${PROJECT_BINARY_DIR}
                                       ${PROJECT_SOURCE_DIR} ${Python_EXECUTABLE})
find_program(PODIA_DPKG_DEB dpkg-deb)
if(PODIA_DPKG_DEB)
  add_test(NAME install.package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/package_test.sh ${PROJECT_BINARY_DIR}
                                        ${Python_EXECUTABLE})
  # both install the whole tree; one at a time. 77: no root for the scratch root's mount namespace
  set_tests_properties(install.consumer install.package PROPERTIES RESOURCE_LOCK podia_install)
  set_tests_properties(install.package PROPERTIES LABELS package SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
if(TARGET podia_python)
  # pyproject.toml: pip install into a venv, building in this tree (setup.py)
  add_test(NAME install.pip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/pip_test.sh ${PROJECT_SOURCE_DIR}
                                    ${PROJECT_BINARY_DIR} ${Python_EXECUTABLE})
  set_tests_properties(install.pip PROPERTIES LABELS package RESOURCE_LOCK podia_install TIMEOUT 300)
endif()
endif()

# The documents cannot drift: every `sh` block of README.md and docs/*.md runs against this
# build's podia, each in a scratch folder; blocks marked `<!-- not run: why -->` are skipped and
# counted (tests/docs/run_blocks.py). Not in a sanitizer build: it checks the documents, and the
# instrumented podia would make its examples slow.
if(NOT PODIA_SANITIZE AND Python_EXECUTABLE)
  set(PODIA_DOCS_ARGS --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
  if(NOT TARGET podia_python)
    list(APPEND PODIA_DOCS_ARGS --no-python)
  endif()
  add_test(NAME docs.blocks COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_blocks.py
                                    ${PODIA_DOCS_ARGS})
  set_tests_properties(docs.blocks PROPERTIES TIMEOUT 300)
  if(TARGET podia_python)
    # docs/python.md's python blocks, each alone in a fresh interpreter: self-contained, and current
    add_test(NAME docs.python_blocks COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_python_blocks.py
                                             ${PROJECT_SOURCE_DIR}/docs/python.md)
    set_tests_properties(docs.python_blocks PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  endif()
endif()

# The house has no arrow that runs back up: every `#include "folder/..."` against docs/design.md's
# table of what each folder includes and its floors (tests/layers/check_includes.py); the self
# test checks that an arrow up a floor fails it.
if(Python_EXECUTABLE)
  add_test(NAME layers.includes COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_includes.py
                                        ${PROJECT_SOURCE_DIR})
  add_test(NAME layers.self_test COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_includes.py
                                         --self-test)
endif()

# The whole tree follows .clang-format (scripts/check_format.sh --fix rewrites what does not).
find_program(PODIA_CLANG_FORMAT clang-format)
if(PODIA_CLANG_FORMAT)
  add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
  set_tests_properties(format PROPERTIES ENVIRONMENT "CLANG_FORMAT=${PODIA_CLANG_FORMAT}")
else()
  message(STATUS "podia: clang-format not found; the format test is left out (scripts/deps.sh installs it)")
endif()

# The command-line fuzz (issue 32): 2,200 mutated inputs of every kind podia reads, from a fixed
# seed, each through podia_main in a forked child (tests/fuzz/fuzz_cli.cpp). Label `fuzz`;
# `build/tests/podia_fuzz_cli --scale K` tries K times as many.
add_executable(podia_fuzz_cli fuzz/fuzz_cli.cpp)
target_link_libraries(podia_fuzz_cli PRIVATE podia_cli podia_warnings)
add_test(NAME fuzz.cli COMMAND podia_fuzz_cli)
set_tests_properties(fuzz.cli PROPERTIES LABELS fuzz TIMEOUT 600)

# Golden values from an integrator that shares no code with podia (tests/golden/README.md):
# podia simulate on the walker, the crawl, the bounce and the fine wavy ground against
# tests/golden/golden.csv, within tolerances set by podia's measured error at dt and dt/2;
# and the same comparison with a 5% change of k_p, which must be caught in every case.
if(Python_EXECUTABLE)
  add_test(NAME golden.reference COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_test.py
                                         $<TARGET_FILE:podia>)
  add_test(NAME golden.catches_a_5pct_change COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_test.py
                                                     $<TARGET_FILE:podia> --set kp=1.05 --expect-mismatch)
  set_tests_properties(golden.reference golden.catches_a_5pct_change PROPERTIES LABELS golden)
endif()
