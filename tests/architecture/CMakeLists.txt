# The modules' arrows (docs/contributing.md, "Modules"), enforced by the build: a module's headers
# are found only by the targets that link it, so an include of a module that is not below fails
# to compile. Each probe is one source file that includes a header and links a module; the
# probes are not part of the build (EXCLUDE_FROM_ALL): the test builds each one and expects the
# upward includes to fail for the header not being found, and the controls to build.
set(mfv_probes "")
# mfv_arrow_probe(<name> <module target> <header> ok|fails)
function(mfv_arrow_probe name target header expect)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/probe_${name}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${header}\"\nint mfv_probe_${name}() { return 0; }\n")
  add_library(probe_${name} OBJECT EXCLUDE_FROM_ALL ${src})
  target_link_libraries(probe_${name} PRIVATE ${target})
  set(mfv_probes ${mfv_probes} "${name}:${expect}" PARENT_SCOPE)
endfunction()

# Controls: a module reaches the modules below it.
mfv_arrow_probe(checks_sees_cases mfv_verify_checks mfv/verify/cases/setup.hpp ok)
mfv_arrow_probe(reports_sees_runner mfv_verify_reports mfv/verify/runner/runner.hpp ok)
mfv_arrow_probe(studies_sees_ranks mfv_verify_studies mfv/verify/ranks/ranks.hpp ok)
mfv_arrow_probe(schemes_sees_kernels mfv_schemes mfv/kernels/kernel.hpp ok)
# Upward includes: each must fail.
mfv_arrow_probe(kernels_to_schemes mfv_kernels mfv/schemes/scheme.hpp fails)
mfv_arrow_probe(schemes_to_verify mfv_schemes mfv/verify/suite/suite.hpp fails)
mfv_arrow_probe(geometry_to_quadrature mfv_geometry mfv/quadrature/integrate.hpp fails)
mfv_arrow_probe(cases_to_suite mfv_verify_cases mfv/verify/suite/suite.hpp fails)
mfv_arrow_probe(ranks_to_studies mfv_verify_ranks mfv/verify/studies/convergence.hpp fails)
mfv_arrow_probe(suite_to_checks mfv_verify_suite mfv/verify/checks/result.hpp fails)
mfv_arrow_probe(studies_to_checks mfv_verify_studies mfv/verify/checks/convergence.hpp fails)
mfv_arrow_probe(checks_to_runner mfv_verify_checks mfv/verify/runner/runner.hpp fails)
mfv_arrow_probe(runner_to_reports mfv_verify_runner mfv/verify/reports/results.hpp fails)
mfv_arrow_probe(reports_to_cli mfv_verify_reports mfv/cli/options.hpp fails)

add_test(NAME architecture_arrows COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} "-DPROBES=${mfv_probes}"
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_arrows.cmake)
set_tests_properties(architecture_arrows PROPERTIES LABELS quick)
