# The verification runner: one target per module (each folder below), linked one way, so that an
# include of a module that is not below fails to build. docs/contributing.md lists them:
#   cases, schemes                  <- lib
#   suite      -> cases, schemes
#   references -> suite, cases      (and the 50-digit twin, lib/oracle)
#   ranks      <- lib/core       (the processes of a command; MPI with -DMFV_MPI=ON)
#   studies    -> cases, schemes, ranks
#   seed       -> references
#   checks     -> cases, suite, schemes, references, studies, seed
#   runner     -> checks
#   reports    -> runner, checks, studies, seed
#   history    -> reports            (SQLite)
#   evaluation -> suite, cases, schemes  (what `mfverify eval` evaluates)
#   cli (the mfverify command) -> everything; nothing depends on it
# MFVerify::verify is all of them, for programs that use the runner as a library.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# mfv_verify_module(<name> SOURCES ... [PUBLIC targets...] [PRIVATE targets...])
function(mfv_verify_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(mfv_verify_${name} ${M_SOURCES})
  add_library(MFVerify::verify_${name} ALIAS mfv_verify_${name})
  target_include_directories(mfv_verify_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:include>)
  target_link_libraries(mfv_verify_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE} mfv_warnings)
  set_target_properties(mfv_verify_${name} PROPERTIES EXPORT_NAME verify_${name})
endfunction()

set(mfv_verify_modules ranks cases schemes suite references studies seed checks runner reports history evaluation)
foreach(module IN LISTS mfv_verify_modules)
  add_subdirectory(${module})
endforeach()
set(MFV_VERIFY_MODULES ${mfv_verify_modules} PARENT_SCOPE)

add_library(mfv_verify INTERFACE)
add_library(MFVerify::verify ALIAS mfv_verify)
foreach(module IN LISTS mfv_verify_modules)
  target_link_libraries(mfv_verify INTERFACE mfv_verify_${module})
endforeach()

add_subdirectory(cli)

# The mutants: deliberately broken variants of the built-in schemes, as a plugin (C ABI only);
# the default library of `mfverify mutants`.
add_library(mfv_mutants MODULE mutants/mutants.cpp)
target_link_libraries(mfv_mutants PRIVATE mfv_plugin_abi mfv_warnings)
set_target_properties(mfv_mutants PROPERTIES PREFIX lib)
add_dependencies(mfverify mfv_mutants)
