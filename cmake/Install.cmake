# Installation and the CMake package (find_package(MFVerify), docs/plugins.md "CMake package").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MFV_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/mfverify)
set(MFV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/MFVerify)

set(mfv_libraries core kernels particles particle_files neighbors fields geometry quadrature oracle schemes batch verify)
foreach(lib IN LISTS mfv_libraries)
  set_target_properties(mfv_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
set_target_properties(mfv_plugin_abi PROPERTIES EXPORT_NAME plugin_abi)
set_target_properties(mfv_warnings PROPERTIES EXPORT_NAME warnings)
list(TRANSFORM mfv_libraries PREPEND mfv_ OUTPUT_VARIABLE mfv_targets)
# The runner's modules (verify/CMakeLists.txt): MFVerify::verify_cases, ... (their EXPORT_NAME).
foreach(module IN LISTS MFV_VERIFY_MODULES)
  list(APPEND mfv_targets mfv_verify_${module})
endforeach()

install(TARGETS ${mfv_targets} mfv_plugin_abi mfv_warnings mfverify EXPORT MFVerifyTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mfv_mutants LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/mfverify)
foreach(dir core kernels particles particle_files neighbors fields geometry quadrature oracle schemes batch)
  install(DIRECTORY lib/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
foreach(module IN LISTS MFV_VERIFY_MODULES)
  install(DIRECTORY verify/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
# Suites and references keep their relative layout (suites name ../../reference/...).
install(DIRECTORY verify/suites DESTINATION ${MFV_INSTALL_DATADIR}/verify)
install(DIRECTORY reference DESTINATION ${MFV_INSTALL_DATADIR})
install(DIRECTORY examples DESTINATION ${MFV_INSTALL_DATADIR})

install(EXPORT MFVerifyTargets NAMESPACE MFVerify:: DESTINATION ${MFV_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/MFVerifyConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/MFVerifyConfig.cmake
                              INSTALL_DESTINATION ${MFV_INSTALL_CMAKEDIR} PATH_VARS MFV_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/MFVerifyConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/MFVerifyConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/MFVerifyConfigVersion.cmake
              cmake/MFVerifyFunctions.cmake DESTINATION ${MFV_INSTALL_CMAKEDIR})
