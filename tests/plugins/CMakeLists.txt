# Examples built in the tree: the CSPM plugin of examples/ (the same source the installed package
# builds) and the C++ external program.
add_library(example_cspm_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/plugin/cspm_plugin.cpp)
target_link_libraries(example_cspm_plugin PRIVATE mfv_plugin_abi)
set_target_properties(example_cspm_plugin PROPERTIES OUTPUT_NAME cspm_plugin PREFIX lib)

# The ABI version 2 example: an operator output (Brookshaw's Laplacian).
add_library(example_brookshaw_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/plugin/brookshaw_plugin.cpp)
target_link_libraries(example_brookshaw_plugin PRIVATE mfv_plugin_abi)
set_target_properties(example_brookshaw_plugin PROPERTIES OUTPUT_NAME brookshaw_plugin PREFIX lib)

# The C++ example of the subprocess protocol (a stand-alone program, links nothing of MFVerify).
add_executable(example_cspm_external ${PROJECT_SOURCE_DIR}/examples/external/cspm_external.cpp)
set_target_properties(example_cspm_external PROPERTIES OUTPUT_NAME cspm_external)


# The C++ route: a scheme written against the Scheme interface, registered with the runner.
add_executable(example_mls_scheme ${PROJECT_SOURCE_DIR}/examples/cpp/mls_scheme.cpp)
target_link_libraries(example_mls_scheme PRIVATE mfv_verify)
target_compile_definitions(example_mls_scheme PRIVATE MFV_DEFAULT_SUITE="${PROJECT_SOURCE_DIR}/verify/suites/default.toml")
add_test(NAME example_mls_scheme COMMAND example_mls_scheme)
set_tests_properties(example_mls_scheme PROPERTIES LABELS quick)

# ABI version 3: a scheme that builds the pair kernel from the per-particle h and the mode it
# receives (mfv_stencil_v3), compared with the built-in sph on the default suite's vh cases.
add_library(vh_sph_plugin MODULE vh_sph_plugin.cpp)
target_link_libraries(vh_sph_plugin PRIVATE mfv_plugin_abi)
set_target_properties(vh_sph_plugin PROPERTIES PREFIX lib)
