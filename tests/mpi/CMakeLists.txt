# The MPI build's tests (-DMFV_MPI=ON): convergence studies and suites under mpiexec on 1, 2 and 3 ranks
# (oversubscribed on a smaller machine) give the same JSON but for times; the halo canary; bad
# input on every rank or on one rank ends all of them with one message and exit 2.
find_package(MPI REQUIRED COMPONENTS CXX)
add_test(NAME mpi_converge COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_converge.py ${MPIEXEC_EXECUTABLE}
         $<TARGET_FILE:mfverify> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(mpi_converge PROPERTIES LABELS "quick;mpi" TIMEOUT 900 PROCESSORS 2)
add_test(NAME mpi_run COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_run.py ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:mfverify>
         $<TARGET_FILE:mfv_mutants> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-run)
set_tests_properties(mpi_run PROPERTIES LABELS "quick;mpi" TIMEOUT 900 PROCESSORS 2)
add_test(NAME mpi_eval COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_eval.py ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:mfverify>
         ${CMAKE_CURRENT_BINARY_DIR}/work-eval)
set_tests_properties(mpi_eval PROPERTIES LABELS "quick;mpi" TIMEOUT 600 PROCESSORS 2)
