# Stored references (the JSON files `mfverify bless` writes), published values (as printed), and
# the oracle report (stored references against the 50-digit twin).
mfv_verify_module(references SOURCES src/reference_file.cpp src/published.cpp src/oracle_report.cpp
                  PUBLIC mfv_verify_suite
                  PRIVATE mfv_verify_cases mfv_verify_schemes mfv_schemes mfv_oracle fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(mfv_verify_references PRIVATE MFV_VERSION="${PROJECT_VERSION}")
