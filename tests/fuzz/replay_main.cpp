// A main() for a libFuzzer target built without libFuzzer (any compiler): runs the target on
// each file named, then on N pseudo-random inputs (SplitMix64 from SEED, lengths 1..MAXLEN), so
// that a target's properties run in the ordinary test suite as a regression test (CTest:
// fuzz_neighbors_replay). A broken property aborts, as under libFuzzer.
//
//   replay [--random N SEED MAXLEN] [FILE...]
// With REPLAY_KEEP=PATH in the environment each random input is written to PATH before it runs,
// so that after an abort PATH holds the input that broke the property.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

unsigned long parse_count(const char* s, const char* what) {
  char* end = nullptr;
  const unsigned long v = std::strtoul(s, &end, 10);
  if (!*s || *end) {
    std::fprintf(stderr, "replay: %s must be a non-negative integer, got '%s'\n", what, s);
    std::exit(2);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  unsigned long random_runs = 0, max_len = 0;
  std::uint64_t state = 0;
  int first_file = 1;
  if (argc >= 5 && std::strcmp(argv[1], "--random") == 0) {
    random_runs = parse_count(argv[2], "N");
    state = parse_count(argv[3], "SEED");
    max_len = parse_count(argv[4], "MAXLEN");
    if (max_len == 0) {
      std::fprintf(stderr, "replay: MAXLEN must be positive\n");
      return 2;
    }
    first_file = 5;
  }
  std::size_t files = 0;
  for (int i = first_file; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "replay: cannot read %s\n", argv[i]);
      return 2;
    }
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++files;
  }
  std::vector<std::uint8_t> buf;
  const char* keep = std::getenv("REPLAY_KEEP");
  for (unsigned long r = 0; r < random_runs; ++r) {
    buf.resize(1 + splitmix64(state) % max_len);
    for (auto& b : buf) b = static_cast<std::uint8_t>(splitmix64(state) >> 56);
    if (keep) std::ofstream(keep, std::ios::binary).write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
    LLVMFuzzerTestOneInput(buf.data(), buf.size());
  }
  std::printf("replay: %zu files and %lu random inputs, no property broken\n", files, random_runs);
  return 0;
}
