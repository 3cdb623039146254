// libFuzzer target: the HDF5 reader (lib/particle_files/src/hdf5.cpp): the bytes written to a
// scratch file and read as a particle file in the group of PySPH's layout, the columns made
// particles under the CSV's rules. libhdf5 runs in the reader's child process, so its crashes
// and loops on damaged files come back as InputErrors (docs/robustness.md).
#include "fuzz_columns.hpp"
#include "fuzz_common.hpp"

#include "mfv/particle_files/hdf5.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mfv::fuzz::write_scratch("particles.h5", mfv::fuzz::as_text(data, size));
  mfv::fuzz::expect_input_error_only([&] {
    mfv::fuzz::particles_of(mfv::read_hdf5_columns(path, "/particles/fluid/arrays"));
  });
  return 0;
}
