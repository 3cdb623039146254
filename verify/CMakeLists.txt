# The verification runner: library (suites, checks, references, outputs) and the mfverify CLI.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_library(mfv_verify src/published.cpp src/seed_tables.cpp src/eval_output.cpp src/classes.cpp src/suite.cpp
            src/canaries.cpp src/interfaces.cpp src/decomposition.cpp src/kernel_checks.cpp src/convergence.cpp src/plots.cpp src/seed_report.cpp src/convergence_report.cpp src/registry.cpp src/external.cpp src/runner.cpp src/mutants.cpp src/random_configs.cpp src/references.cpp src/results.cpp src/oracle.cpp)
add_library(MFVerify::verify ALIAS mfv_verify)
target_include_directories(mfv_verify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_verify PUBLIC mfv_schemes mfv_fields mfv_geometry mfv_quadrature mfv_oracle
                      PRIVATE fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX mfv_warnings
                      ${CMAKE_DL_LIBS})
target_compile_definitions(mfv_verify PRIVATE MFV_VERSION="${PROJECT_VERSION}")

add_executable(mfverify src/main.cpp src/eval_command.cpp src/generate_command.cpp src/seed_tables_command.cpp
               src/run_command.cpp src/continuous_command.cpp src/report_command.cpp
               src/converge_command.cpp src/paths.cpp src/bench_command.cpp)
target_link_libraries(mfverify PRIVATE mfv_verify mfv_batch fmt::fmt CLI11::CLI11 mfv_warnings)
target_compile_definitions(mfverify PRIVATE MFV_VERSION="${PROJECT_VERSION}" MFV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The mutants: deliberately broken variants of the built-in schemes, as a plugin (C ABI only);
# the default library of `mfverify mutants`.
add_library(mfv_mutants MODULE mutants/mutants.cpp)
target_link_libraries(mfv_mutants PRIVATE mfv_plugin_abi mfv_warnings)
set_target_properties(mfv_mutants PROPERTIES PREFIX lib)
add_dependencies(mfverify mfv_mutants)
target_compile_definitions(mfverify PRIVATE MFV_MUTANTS_PLUGIN="$<TARGET_FILE:mfv_mutants>"
                           MFV_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}/mfverify"
                           MFV_INSTALL_PLUGINDIR="${CMAKE_INSTALL_LIBDIR}/mfverify")
