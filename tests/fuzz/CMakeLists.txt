# libFuzzer targets, one per parser and one for the neighbour searches (docs/robustness.md,
# "Fuzzing"). Built only with -DMFV_FUZZ=ON and clang: scripts/fuzz.sh configures build-fuzz with
# the whole project compiled -fsanitize=fuzzer-no-link,address,undefined and links each target
# with -fsanitize=fuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MFV_FUZZ=ON needs clang (libFuzzer); configure with CMAKE_CXX_COMPILER=clang++-14")
endif()

set(mfv_fuzz_targets "")
# mfv_add_fuzzer(<name> <libs...>): tests/fuzz/<name>.cpp -> executable <name>.
function(mfv_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} mfv_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set(mfv_fuzz_targets ${mfv_fuzz_targets} ${name} PARENT_SCOPE)
endfunction()

mfv_add_fuzzer(fuzz_number mfv_core)
mfv_add_fuzzer(fuzz_particle_csv mfv_particles)
mfv_add_fuzzer(fuzz_external_output mfv_verify)
mfv_add_fuzzer(fuzz_reference_json mfv_verify)
mfv_add_fuzzer(fuzz_suite_toml mfv_verify)
mfv_add_fuzzer(fuzz_interface_toml mfv_verify)
mfv_add_fuzzer(fuzz_polygon_csv mfv_geometry)
mfv_add_fuzzer(fuzz_mesh mfv_geometry)
mfv_add_fuzzer(fuzz_published_csv mfv_verify)
mfv_add_fuzzer(fuzz_results_json mfv_verify)
mfv_add_fuzzer(fuzz_compare_toml mfv_verify)
mfv_add_fuzzer(fuzz_history_db mfv_verify)
mfv_add_fuzzer(fuzz_neighbors mfv_batch)
mfv_add_fuzzer(fuzz_vtk mfv_particle_files)
mfv_add_fuzzer(fuzz_hdf5 mfv_particle_files)
mfv_add_fuzzer(fuzz_hdf5_reply mfv_particle_files)
add_custom_target(fuzzers DEPENDS ${mfv_fuzz_targets})
