# Reports: the console summary, JSON and JUnit of a run, the comparison of two runs, the eval CSV, plots (gnuplot) and VTK,
# the convergence report and the seed report.
mfv_verify_module(reports SOURCES src/results.cpp src/eval_output.cpp src/plots.cpp src/convergence_report.cpp src/convergence_json.cpp src/operator_pages.cpp src/seed_report.cpp src/markdown_html.cpp src/compare.cpp
                  PUBLIC mfv_verify_runner mfv_verify_checks mfv_verify_studies
                  PRIVATE mfv_verify_seed mfv_verify_references mfv_verify_cases mfv_verify_schemes mfv_schemes fmt::fmt
                          nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_compile_definitions(mfv_verify_reports PRIVATE MFV_VERSION="${PROJECT_VERSION}")
