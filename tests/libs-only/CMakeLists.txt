# The tests of a MFV_LIBS_ONLY build (see the top-level CMakeLists.txt): the batch loops against
# the generic engine (tests/batch/test_batch.cpp) and the fuzz_neighbors replay, as in
# tests/CMakeLists.txt but with Boost.Test header-only (no compiled Boost library is needed for
# the target processor). Cross builds run them through CMAKE_CROSSCOMPILING_EMULATOR.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_path(MFV_BOOST_TEST_INCLUDE boost/test/included/unit_test.hpp REQUIRED)
set(src ${PROJECT_SOURCE_DIR}/tests)
# Boost.Test's implementation included before the test's own #include <boost/test/unit_test.hpp>.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_batch_header_only.cpp
     CONTENT "#define BOOST_TEST_MODULE batch\n#include <boost/test/included/unit_test.hpp>\n#include \"${src}/batch/test_batch.cpp\"\n")
add_executable(test_batch ${CMAKE_CURRENT_BINARY_DIR}/test_batch_header_only.cpp)
target_include_directories(test_batch PRIVATE ${src}/common)
target_include_directories(test_batch SYSTEM PRIVATE ${MFV_BOOST_TEST_INCLUDE})
target_compile_definitions(test_batch PRIVATE MFV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_batch PRIVATE mfv_batch OpenMP::OpenMP_CXX mfv_warnings)
add_test(NAME batch COMMAND test_batch)
set_tests_properties(batch PROPERTIES ENVIRONMENT OMP_NUM_THREADS=2)

add_executable(test_fuzz_neighbors_replay ${src}/fuzz/fuzz_neighbors.cpp ${src}/fuzz/replay_main.cpp)
target_link_libraries(test_fuzz_neighbors_replay PRIVATE mfv_batch mfv_warnings)
file(GLOB mfv_neighbor_seeds ${src}/fuzz/seeds/neighbors/*.bin)
add_test(NAME fuzz_neighbors_replay COMMAND test_fuzz_neighbors_replay --random 20000 1 400 ${mfv_neighbor_seeds})
set_tests_properties(fuzz_neighbors_replay PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
