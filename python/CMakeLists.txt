# The Python module: the package python/mfverify (pure Python) around the extension _mfverify
# (src/module.cpp). Built into build/python/mfverify, so that PYTHONPATH=build/python finds it;
# `cmake --install` puts it where Debian's python3 finds packages.
find_package(OpenMP REQUIRED COMPONENTS CXX)
pybind11_add_module(mfv_python MODULE src/module.cpp)
set_target_properties(mfv_python PROPERTIES OUTPUT_NAME _mfverify LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/mfverify)
target_link_libraries(mfv_python PRIVATE mfv_verify mfv_particle_files fmt::fmt OpenMP::OpenMP_CXX)
target_compile_definitions(mfv_python PRIVATE MFV_VERSION="${PROJECT_VERSION}" MFV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MFV_INSTALLED_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/mfverify")

set(mfv_python_files __init__.py testing.py)
foreach(f IN LISTS mfv_python_files)
  configure_file(mfverify/${f} ${PROJECT_BINARY_DIR}/python/mfverify/${f} COPYONLY)
endforeach()
# Where the build tree's copy finds the suites: the source tree (the installed one: its data).
file(WRITE ${PROJECT_BINARY_DIR}/python/mfverify/_build_tree "${PROJECT_SOURCE_DIR}\n")

# Where Debian's python3 looks: /usr/lib/python3/dist-packages for the system prefix,
# PREFIX/lib/python3.X/dist-packages for /usr/local (other prefixes: PYTHONPATH=that directory).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(mfv_python_default lib/python3/dist-packages)
else()
  set(mfv_python_default lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(MFV_PYTHON_INSTALL_DIR ${mfv_python_default} CACHE PATH "where cmake --install puts the Python package, relative to the prefix")
install(TARGETS mfv_python LIBRARY DESTINATION ${MFV_PYTHON_INSTALL_DIR}/mfverify)
list(TRANSFORM mfv_python_files PREPEND mfverify/)
install(FILES ${mfv_python_files} DESTINATION ${MFV_PYTHON_INSTALL_DIR}/mfverify)
