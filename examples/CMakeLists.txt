# MFVerify's examples as a separate project built against the installed package:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<MFVerify prefix>
#   cmake --build build-examples && ctest --test-dir build-examples
# (tests/package does exactly this against a temporary installation.)
cmake_minimum_required(VERSION 3.25)
project(MFVerifyExamples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(MFVerify 0.1 REQUIRED)
enable_testing()

# 1. A plugin: the C ABI only (mfv/schemes/plugin.h), CSPM in double.
add_library(cspm_plugin MODULE plugin/cspm_plugin.cpp)
target_link_libraries(cspm_plugin PRIVATE MFVerify::plugin_abi)
mfverify_add_scheme_suite(NAME example_plugin PLUGIN cspm_plugin)
# ... and of ABI version 2: an operator output, Brookshaw's Laplacian.
add_library(brookshaw_plugin MODULE plugin/brookshaw_plugin.cpp)
target_link_libraries(brookshaw_plugin PRIVATE MFVerify::plugin_abi)
mfverify_add_scheme_suite(NAME example_plugin_v2 PLUGIN brookshaw_plugin)

# 2. A subprocess: a stand-alone program (links nothing of MFVerify) and a Python script.
add_executable(cspm_external external/cspm_external.cpp)
mfverify_add_scheme_suite(NAME example_external EXTERNAL $<TARGET_FILE:cspm_external> CLAIMS 0,1 SAME_AS cspm)
find_program(PYTHON3 python3)
if(PYTHON3)
  mfverify_add_scheme_suite(NAME example_python EXTERNAL "${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/external/cspm.py"
                            CLAIMS 0,1 SAME_AS cspm FILTER "*/1d-*/cubic/*" "*/2d-uniform/cubic/*")
endif()

# 3. The C++ route: a scheme written against mfv/schemes/scheme.hpp, linked with MFVerify::verify.
add_executable(mls_scheme cpp/mls_scheme.cpp)
target_link_libraries(mls_scheme PRIVATE MFVerify::verify)
target_compile_definitions(mls_scheme PRIVATE MFV_DEFAULT_SUITE="${MFVerify_DEFAULT_SUITE}")
add_test(NAME example_mls_scheme COMMAND mls_scheme)
