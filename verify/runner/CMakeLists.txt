# The runner: selection by filters, dispatch of a suite's checks over its cases, bless, and the
# harness's own detection-power (mutants) and false-alarm (random configurations) runs.
mfv_verify_module(runner SOURCES src/selection.cpp src/run_cases.cpp src/run_suite.cpp src/spread.cpp src/bless.cpp src/mutants.cpp
                                 src/random_configs.cpp
                  PUBLIC mfv_verify_checks mfv_verify_suite mfv_verify_ranks
                  PRIVATE mfv_verify_cases mfv_verify_references mfv_verify_studies mfv_verify_schemes fmt::fmt)
