// libFuzzer target: the decoder of the HDF5 reader's reply (lib/particle_files/src/hdf5.cpp,
// decode_hdf5_reply), the bytes its reading process sends back, and the columns made particles
// under the CSV's rules. The part of the HDF5 reader that runs in mfverify's own process; libhdf5
// itself runs in the child that fuzz_hdf5 feeds (docs/robustness.md).
#include "fuzz_columns.hpp"
#include "fuzz_common.hpp"

#include "mfv/particle_files/hdf5.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view reply = mfv::fuzz::as_text(data, size);
  mfv::fuzz::expect_input_error_only([&] {
    mfv::fuzz::particles_of(mfv::decode_hdf5_reply(reply, "particles.h5"));
  });
  return 0;
}
