# The bad-input corpus (docs/robustness.md): hostile inputs in every format mfverify reads, each
# with the exact message and exit code it must produce. One CTest test per case of cases.txt
# (labels quick, corpus): ctest -L corpus.
add_executable(corpus_runner run_corpus.cpp)
target_link_libraries(corpus_runner PRIVATE mfv_warnings)

# Hostile plugins: one library per variant of plugins/hostile_plugin.cpp, in one directory.
set(corpus_plugins ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(corpus_plugin_targets "")
foreach(variant NAN_VALUE INF_VALUE BAD_STATUS ERROR_STATUS BUILTIN_NAME BAD_DIMENSIONS ONLY_1D BAD_EPSILON ABI_VERSION NO_ENTRY NULL_TABLE
                V2_BAD_OPERATOR V2_NO_OUTPUTS)
  string(TOLOWER ${variant} lower)
  add_library(corpus_plugin_${lower} MODULE plugins/hostile_plugin.cpp)
  target_link_libraries(corpus_plugin_${lower} PRIVATE mfv_plugin_abi)
  target_compile_definitions(corpus_plugin_${lower} PRIVATE HOSTILE_${variant})
  set_target_properties(corpus_plugin_${lower} PROPERTIES OUTPUT_NAME ${lower} PREFIX lib
                        LIBRARY_OUTPUT_DIRECTORY ${corpus_plugins})
  list(APPEND corpus_plugin_targets corpus_plugin_${lower})
endforeach()
add_dependencies(corpus_runner ${corpus_plugin_targets})

set(manifest ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${manifest})
file(STRINGS ${manifest} headers REGEX "^\\[case [a-z0-9_]+\\]$")
set(runner_args --mfverify $<TARGET_FILE:mfverify> --manifest ${manifest} --corpus ${CMAKE_CURRENT_SOURCE_DIR}
    --plugins ${corpus_plugins} --work ${CMAKE_CURRENT_BINARY_DIR}/work --timeout 20)
foreach(header ${headers})
  string(REGEX REPLACE "^\\[case ([a-z0-9_]+)\\]$" "\\1" name "${header}")
  add_test(NAME corpus_${name} COMMAND corpus_runner ${runner_args} --case ${name})
  set_tests_properties(corpus_${name} PROPERTIES LABELS "quick;corpus" TIMEOUT 30)
endforeach()
