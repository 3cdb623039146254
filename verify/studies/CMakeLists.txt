# Studies: refinement studies (norms, observed orders, GCI) and the smoothing / discretisation
# decomposition of the error (continuous forms by quadrature).
mfv_verify_module(studies SOURCES src/convergence.cpp src/decomposition.cpp src/progress.cpp
                  PUBLIC mfv_verify_cases mfv_verify_ranks mfv_quadrature mfv_geometry mfv_schemes
                  PRIVATE mfv_verify_schemes fmt::fmt OpenMP::OpenMP_CXX)
