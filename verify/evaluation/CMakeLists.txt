# Evaluation: one scheme on one particle set with the options of `mfverify eval` (the command and
# the Python module share it).
mfv_verify_module(evaluation SOURCES src/evaluation.cpp
                  PUBLIC mfv_particles mfv_schemes mfv_verify_ranks
                  PRIVATE mfv_verify_suite mfv_verify_cases mfv_verify_schemes mfv_geometry mfv_core)
