# The 50-digit twin of the reference library (header only, Boost.Multiprecision): the oracle of
# the tests and of `mfverify oracle`. Depends on core only, so that a test of any module can
# compare against it without linking the runner.
find_package(Boost 1.74 REQUIRED)
add_library(mfv_oracle INTERFACE)
add_library(MFVerify::oracle ALIAS mfv_oracle)
target_include_directories(mfv_oracle INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_oracle INTERFACE mfv_core Boost::headers)
