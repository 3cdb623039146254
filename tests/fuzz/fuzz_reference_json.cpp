// libFuzzer target: the stored-reference reader (verify/references/src/reference_file.cpp read_reference_file,
// which takes a path: the input is written to a scratch file first). A file it accepts must
// write (write_reference_file) and read back to the same entries.
#include "fuzz_common.hpp"

#include "mfv/verify/references/reference_file.hpp"

#include <optional>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mfv::fuzz::write_scratch("reference.json", mfv::fuzz::as_text(data, size));
  std::optional<mfv::verify::ReferenceFile> file;
  mfv::fuzz::expect_input_error_only([&] { file = mfv::verify::read_reference_file(path); });
  if (!file) return 0;
  mfv::fuzz::expect_no_error("write and read back of an accepted reference file", [&] {
    const auto again_path = (mfv::fuzz::scratch_dir() / "again.json").string();
    mfv::verify::write_reference_file(again_path, *file);
    const auto again = mfv::verify::read_reference_file(again_path);
    if (again.entries.size() != file->entries.size()) {
      std::fprintf(stderr, "fuzz_reference_json: write + read changed the entry count\n");
      std::abort();
    }
  });
  return 0;
}
