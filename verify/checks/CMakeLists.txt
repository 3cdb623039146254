# Checks: one file per check type (reproduction, moments, same-as, reference, published, canary,
# kernels, decomposition, convergence, precision, neighbors, conditioning,
# sides), each behind its typed specification (suite/check_spec.hpp).
mfv_verify_module(checks
                  SOURCES src/result.cpp src/claims.cpp src/common.cpp src/reproduction.cpp src/same_as.cpp src/moments.cpp
                          src/reference.cpp src/decomposition.cpp src/published.cpp src/canary.cpp src/kernels.cpp
                          src/convergence.cpp src/precision.cpp src/neighbors.cpp src/conditioning.cpp src/sides.cpp src/conservation.cpp
                  PUBLIC mfv_verify_cases mfv_verify_suite mfv_verify_schemes mfv_verify_references mfv_verify_studies
                  PRIVATE mfv_verify_seed mfv_batch mfv_geometry mfv_oracle mfv_quadrature fmt::fmt OpenMP::OpenMP_CXX)
