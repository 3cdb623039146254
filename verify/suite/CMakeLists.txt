# Suites: the TOML format (cases, schemes and their claims, typed checks, tolerance policy).
mfv_verify_module(suite SOURCES src/suite.cpp PUBLIC mfv_verify_cases mfv_schemes PRIVATE mfv_verify_schemes mfv_kernels tomlplusplus::tomlplusplus)
