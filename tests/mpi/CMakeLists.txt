# MPI sweeps against one process: results.csv and cells.csv byte for byte (compare.sh says how).
# Included from tests/CMakeLists.txt only when PODIA_WITH_MPI found MPI.
set(podia_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
set(podia_mpi_compare ${CMAKE_CURRENT_SOURCE_DIR}/compare.sh)
set(podia_mpi_work ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME mpi.sweep_2_ranks
         COMMAND ${podia_mpi_compare} ranks ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:podia> ${podia_mpi_work}/ranks2 2)
add_test(NAME mpi.sweep_3_ranks
         COMMAND ${podia_mpi_compare} ranks ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:podia> ${podia_mpi_work}/ranks3 3)
add_test(NAME mpi.resume_1_to_2_ranks
         COMMAND ${podia_mpi_compare} resume ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:podia> ${podia_mpi_work}/resume)
add_test(NAME mpi.rank_killed_then_resume_on_3
         COMMAND ${podia_mpi_compare} kill ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:podia> ${podia_mpi_work}/kill)
add_test(NAME mpi.boundary_3_ranks
         COMMAND ${podia_mpi_compare} boundary ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:podia> ${podia_mpi_work}/boundary3 3)
set_tests_properties(mpi.sweep_2_ranks mpi.sweep_3_ranks mpi.resume_1_to_2_ranks mpi.rank_killed_then_resume_on_3
                     mpi.boundary_3_ranks
                     PROPERTIES ENVIRONMENT "${podia_mpi_env}" LABELS mpi TIMEOUT 300 RUN_SERIAL TRUE)
