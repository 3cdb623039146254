# The mfverify command: one file per command (its arguments, registration with CLI11, run
# function), and what the commands share (mfv/cli/options.hpp: exit codes, option parsing, data
# paths; also used by `mfverify bench`, bench/command). Nothing in the library depends on it.
add_library(mfv_cli_options STATIC options.cpp paths.cpp)
target_include_directories(mfv_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mfv_cli_options PUBLIC mfv_core PRIVATE mfv_warnings)
target_compile_definitions(mfv_cli_options PRIVATE MFV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MFV_MUTANTS_PLUGIN="$<TARGET_FILE:mfv_mutants>"
                           MFV_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}/mfverify"
                           MFV_INSTALL_PLUGINDIR="${CMAKE_INSTALL_LIBDIR}/mfverify")

add_executable(mfverify main.cpp eval_command.cpp generate_command.cpp seed_tables_command.cpp run_command.cpp
               bless_command.cpp oracle_command.cpp mutants_command.cpp random_command.cpp continuous_command.cpp
               report_command.cpp converge_command.cpp scheme_options.cpp kernels_command.cpp compare_command.cpp
               history_command.cpp)
target_link_libraries(mfverify PRIVATE mfv_cli_options mfv_bench_command mfv_verify mfv_particle_files fmt::fmt CLI11::CLI11 mfv_warnings)
target_compile_definitions(mfverify PRIVATE MFV_VERSION="${PROJECT_VERSION}")
# Where the docs and scripts run it from: build/verify/mfverify.
set_target_properties(mfverify PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/verify)
