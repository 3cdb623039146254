# Installs MFVerify into a temporary prefix, builds examples/ as a separate project against it
# with find_package(MFVerify), and runs that project's tests (mfverify run --plugin on the
# example plugins of ABI versions 1 and 2, --external on the example programs, the C++ MLS scheme).
# -DBUILD=<MFVerify build dir> -DWORK=<scratch dir> [-DCXX=<compiler> -DCXX_FLAGS=<flags of that build>]
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
step("install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f bin/mfverify include/mfv/schemes/plugin.h include/mfv/verify/schemes/registry.hpp lib/cmake/MFVerify/MFVerifyConfig.cmake
          share/mfverify/verify/suites/default.toml share/mfverify/reference/tolerances.toml share/mfverify/examples/CMakeLists.txt)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the installation lacks ${f}")
  endif()
endforeach()
set(same_compiler "")
if(CXX)
  list(APPEND same_compiler -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
endif()
step("configure examples" ${CMAKE_COMMAND} -S ${prefix}/share/mfverify/examples -B ${WORK}/examples -DCMAKE_PREFIX_PATH=${prefix}
     -DCMAKE_BUILD_TYPE=Release ${same_compiler})
step("build examples" ${CMAKE_COMMAND} --build ${WORK}/examples -j2)
step("test examples" ${CMAKE_CTEST_COMMAND} --test-dir ${WORK}/examples --output-on-failure)
message(STATUS "${last_output}")
if(NOT last_output MATCHES "100% tests passed, 0 tests failed out of 5")
  message(FATAL_ERROR "expected the 5 example tests to pass:\n${last_output}")
endif()
# The installed mfverify finds its installed data (default suite) on its own.
step("installed mfverify run" ${prefix}/bin/mfverify run --filter "published/*")
if(NOT last_output MATCHES "prefix/share/mfverify/verify/suites/default.toml" OR NOT last_output MATCHES "RESULT: PASS")
  message(FATAL_ERROR "the installed mfverify did not run its installed default suite:\n${last_output}")
endif()

# The installed Python package (when built): found with PYTHONPATH=PREFIX/<its directory>, it finds
# the installed data and runs a check.
if(PYTHON)
  file(WRITE ${WORK}/installed_package.py
       "import sys\nimport mfverify\nsys.path.insert(0, '${prefix}/share/mfverify/examples/python')\nfrom numpy_cspm import cspm\n"
       "r = mfverify.check(cspm, claims=[0, 1], filter='*/2d-perturbed/cubic/*', same_as='cspm')\n"
       "print(mfverify.__file__, mfverify.data_path('verify/suites/default.toml'), r.passed)\n")
  step("installed Python package" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} PYTHONDONTWRITEBYTECODE=1 ${PYTHON}
       ${WORK}/installed_package.py)
  if(NOT last_output MATCHES "^${prefix}/${PYTHON_DIR}/mfverify/__init__.py ${prefix}/share/mfverify/verify/suites/default.toml True")
    message(FATAL_ERROR "the installed Python package did not run from the prefix:\n${last_output}")
  endif()
endif()
