# The verification runner: library (checks, published values, outputs) and the mfverify CLI.
add_library(mfv_verify src/published.cpp src/seed_tables.cpp src/eval_output.cpp)
add_library(MFVerify::verify ALIAS mfv_verify)
target_include_directories(mfv_verify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mfv_verify PUBLIC mfv_schemes mfv_fields PRIVATE fmt::fmt mfv_warnings)

add_executable(mfverify src/main.cpp src/eval_command.cpp src/generate_command.cpp src/seed_tables_command.cpp)
target_link_libraries(mfverify PRIVATE mfv_verify fmt::fmt CLI11::CLI11 mfv_warnings)
target_compile_definitions(mfverify PRIVATE MFV_VERSION="${PROJECT_VERSION}" MFV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
