# Boost.Test suites, one executable per module, registered with CTest.
# Tiers: test cases decorated with boost::unit_test::label("full") are the slow tier. Every
# executable runs its quick tier by default (label "quick"); with -DMFV_FULL_TESTS=ON the full
# tier is registered too (label "full"), e.g. ctest -L full.
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)

add_library(mfv_test_support INTERFACE)
target_include_directories(mfv_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(mfv_test_support INTERFACE Boost::unit_test_framework mfv_warnings)
target_compile_definitions(mfv_test_support INTERFACE BOOST_TEST_DYN_LINK
                           MFV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# mfv_add_test(<name> SOURCES ... LIBS ... [FULL])
function(mfv_add_test name)
  cmake_parse_arguments(T "FULL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(test_${name} ${T_SOURCES})
  target_link_libraries(test_${name} PRIVATE mfv_test_support ${T_LIBS})
  if(T_FULL)
    add_test(NAME ${name} COMMAND test_${name} --run_test=!@full)
  else()
    add_test(NAME ${name} COMMAND test_${name})
  endif()
  set_tests_properties(${name} PROPERTIES LABELS quick)
  if(T_FULL AND MFV_FULL_TESTS)
    add_test(NAME ${name}_full COMMAND test_${name} --run_test=@full)
    set_tests_properties(${name}_full PROPERTIES LABELS full)
  endif()
endfunction()

mfv_add_test(kernels SOURCES kernels/test_kernels.cpp LIBS mfv_kernels mfv_particles mfv_oracle)
mfv_add_test(particles SOURCES particles/test_particles.cpp LIBS mfv_particles)
mfv_add_test(particle_files SOURCES particle_files/test_particle_files.cpp LIBS mfv_particle_files mfv_particles)
# The installed VTK's, meshio's and h5py's writers run afresh (full tier; skipped, 77, without
# python3-vtk9): every file they write gives the CSV's eval output bit for bit.
if(MFV_FULL_TESTS)
  add_test(NAME particle_files_fresh_writers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/particle_files/fresh_writers.py
           $<TARGET_FILE:mfverify> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/particle-files-fresh)
  set_tests_properties(particle_files_fresh_writers PROPERTIES LABELS full SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
mfv_add_test(neighbors SOURCES neighbors/test_neighbors.cpp LIBS mfv_neighbors mfv_particles FULL)
mfv_add_test(core SOURCES core/test_blocked_product.cpp LIBS mfv_core)
mfv_add_test(fields SOURCES fields/test_fields.cpp LIBS mfv_fields)
mfv_add_test(schemes_reproduction SOURCES schemes/test_reproduction.cpp LIBS mfv_schemes mfv_fields FULL)
mfv_add_test(schemes SOURCES schemes/test_schemes.cpp LIBS mfv_schemes mfv_fields)
mfv_add_test(batch SOURCES batch/test_batch.cpp LIBS mfv_batch OpenMP::OpenMP_CXX)
# The neighbour-search fuzz target's properties (tests/fuzz/fuzz_neighbors.cpp) as a regression
# test without libFuzzer: its seeds and 20,000 pseudo-random inputs (tests/fuzz/replay_main.cpp).
add_executable(test_fuzz_neighbors_replay fuzz/fuzz_neighbors.cpp fuzz/replay_main.cpp)
target_link_libraries(test_fuzz_neighbors_replay PRIVATE mfv_batch mfv_warnings)
file(GLOB mfv_neighbor_seeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/neighbors/*.bin)
add_test(NAME fuzz_neighbors_replay COMMAND test_fuzz_neighbors_replay --random 20000 1 400 ${mfv_neighbor_seeds})
# One OpenMP thread: the sets are of at most 48 particles, and with the other tests on the cores
# (ctest -j) two threads' barriers on 20,000 tiny searches cost far more than the searches.
set_tests_properties(fuzz_neighbors_replay PROPERTIES LABELS quick ENVIRONMENT OMP_NUM_THREADS=1)
mfv_add_test(schemes_oracle SOURCES schemes/test_oracle.cpp LIBS mfv_schemes mfv_fields mfv_oracle FULL)
mfv_add_test(seed_tables SOURCES verify/test_seed_tables.cpp LIBS mfv_verify)
add_subdirectory(cli)
add_subdirectory(architecture)
add_subdirectory(corpus)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.10 REQUIRED)
mfv_add_test(runner SOURCES verify/test_runner.cpp LIBS mfv_verify nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_include_directories(test_runner PRIVATE ${PROJECT_SOURCE_DIR}/verify/runner/src)  # spread.hpp, white box
mfv_add_test(geometry SOURCES geometry/test_geometry.cpp LIBS mfv_geometry mfv_particles)
mfv_add_test(quadrature SOURCES quadrature/test_quadrature.cpp LIBS mfv_quadrature mfv_fields mfv_oracle FULL)
mfv_add_test(decomposition SOURCES verify/test_decomposition.cpp LIBS mfv_verify)
mfv_add_test(convergence SOURCES verify/test_convergence.cpp LIBS mfv_verify)
mfv_add_test(reports SOURCES verify/test_reports.cpp LIBS mfv_verify)
find_package(SQLite3 REQUIRED)
mfv_add_test(history SOURCES verify/test_history.cpp LIBS mfv_verify SQLite::SQLite3)
mfv_add_test(random SOURCES verify/test_random.cpp LIBS mfv_verify FULL)
add_subdirectory(plugins)
if(MFV_MPI)
  add_subdirectory(mpi)
endif()
mfv_add_test(plugins SOURCES verify/test_plugins.cpp LIBS mfv_verify FULL)
target_compile_definitions(test_plugins PRIVATE MFV_CSPM_PLUGIN="$<TARGET_FILE:example_cspm_plugin>"
                           MFV_BROOKSHAW_PLUGIN="$<TARGET_FILE:example_brookshaw_plugin>"
                           MFV_CSPM_EXTERNAL="$<TARGET_FILE:example_cspm_external>"
                           MFV_MUTANTS_PLUGIN="$<TARGET_FILE:mfv_mutants>")
add_dependencies(test_plugins example_cspm_plugin example_brookshaw_plugin example_cspm_external mfv_mutants)
mfv_add_test(library_checks SOURCES verify/test_library_checks.cpp LIBS mfv_verify)
mfv_add_test(user_schemes SOURCES verify/test_user_schemes.cpp LIBS mfv_verify nlohmann_json::nlohmann_json)
target_compile_definitions(test_user_schemes PRIVATE MFV_CSPM_EXTERNAL="$<TARGET_FILE:example_cspm_external>")
add_dependencies(test_user_schemes example_cspm_external)

# The CMake package: install to a temporary prefix, build examples/ against it, run its tests.
# The examples are built with this build's compiler and flags: an instrumented build
# (scripts/sanitize.sh) installs instrumented libraries, which only link with the same flags.
set(mfv_package_python "")
if(MFV_PYTHON)
  set(mfv_package_python -DPYTHON=${Python_EXECUTABLE} -DPYTHON_DIR=${MFV_PYTHON_INSTALL_DIR})
endif()
add_test(NAME package_examples COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package
         -DCXX=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" ${mfv_package_python}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.cmake)
set_tests_properties(package_examples PROPERTIES LABELS quick)

# The docs are executed: the README's and the tutorial's console samples run and print what the
# pages say (tests/docs/check_samples.py), and docs/cli.md is the program's own help.
find_program(MFV_PYTHON3 python3 REQUIRED)
add_test(NAME docs_samples COMMAND ${MFV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_samples.py --build ${PROJECT_BINARY_DIR}
         --source ${PROJECT_SOURCE_DIR} README.md docs/tutorial.md)
add_test(NAME docs_cli_reference COMMAND ${MFV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/cli_reference.py --build ${PROJECT_BINARY_DIR}
         --source ${PROJECT_SOURCE_DIR} --check)
set_tests_properties(docs_samples docs_cli_reference PROPERTIES LABELS "quick;docs")
if(MFV_FULL_TESTS)
  add_test(NAME docs_samples_full COMMAND ${MFV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_samples.py --build ${PROJECT_BINARY_DIR}
           --source ${PROJECT_SOURCE_DIR} --full docs/tutorial.md)
  set_tests_properties(docs_samples_full PROPERTIES LABELS "full;docs")
  # The default suite against one-token mutations of lib/ (scripts/mutate.py): ours and three
  # independent sets, each at least 90 % killed. 5-150 s per mutation; one scratch tree.
  foreach(set mutations mutations-independent mutations-fresh mutations-third)
    add_test(NAME ${set} COMMAND ${MFV_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/mutate.py --build ${PROJECT_BINARY_DIR}/mutants
             --set ${PROJECT_SOURCE_DIR}/scripts/${set}.toml)
    set_tests_properties(${set} PROPERTIES LABELS "full;mutations" RESOURCE_LOCK mutants TIMEOUT 14400)
  endforeach()
endif()

# The Python module (python/, built when pybind11 is found): its tests and the example's, with
# pytest, on the build tree's package (nothing written into the source tree).
if(MFV_PYTHON)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py
                                      ${PROJECT_SOURCE_DIR}/examples/python/test_numpy_cspm.py)
  set_tests_properties(python_module PROPERTIES LABELS quick ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MFVERIFY=$<TARGET_FILE:mfverify>")
  # PySPH's GradientCorrection as a callable (full tier; its tests skip without python3-pysph).
  if(MFV_FULL_TESTS)
    add_test(NAME python_pysph COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs ${CMAKE_CURRENT_SOURCE_DIR}/python/test_pysph.py)
    set_tests_properties(python_pysph PROPERTIES LABELS full TIMEOUT 900 ENVIRONMENT
                         "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
