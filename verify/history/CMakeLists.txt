# History: the runs of a suite in one SQLite file (record, read back for compare, trend report).
# SQLite stays inside this module's translation units.
find_package(SQLite3 REQUIRED)
mfv_verify_module(history SOURCES src/database.cpp src/history_report.cpp
                  PUBLIC mfv_verify_reports
                  PRIVATE SQLite::SQLite3 mfv_core fmt::fmt)
