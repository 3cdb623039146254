#include "mfv/verify/ranks/ranks.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace mfv::verify {

namespace {

class Serial final : public Ranks {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }

 protected:
  std::vector<std::string> exchange(std::string_view mine) const override { return {std::string(mine)}; }
};

std::unique_ptr<Ranks>& current() {
  static std::unique_ptr<Ranks> ranks;
  return ranks;
}

template <typename Pick>
std::vector<long double> all_reduce(const Ranks& ranks, std::vector<long double> mine, Pick pick) {
  std::string bytes(mine.size() * sizeof(long double), '\0');
  std::memcpy(bytes.data(), mine.data(), bytes.size());
  for (const auto& theirs : ranks.all_gather(bytes)) {
    if (theirs.size() != bytes.size()) throw std::logic_error("all_min / all_max: ranks gave different lengths");
    for (std::size_t k = 0; k < mine.size(); ++k) {
      long double v;
      std::memcpy(&v, theirs.data() + k * sizeof(long double), sizeof v);
      mine[k] = pick(mine[k], v);
    }
  }
  return mine;
}

}  // namespace

const Ranks& serial_ranks() {
  static const Serial serial;
  return serial;
}

const Ranks& process_ranks() { return current() ? *current() : serial_ranks(); }

void set_process_ranks(std::unique_ptr<Ranks> ranks) { current() = std::move(ranks); }

std::vector<std::string> Ranks::all_gather(std::string_view mine) const {
  if (size() == 1) return {std::string(mine)};
  // Each rank's bytes behind a status: '.' for data, 'I' or 'E' + message for a failure.
  std::string framed(".");
  framed.append(mine);
  auto all = exchange(framed);
  for (std::size_t r = 0; r < all.size(); ++r)
    if (all[r].empty() || all[r][0] != '.')
      throw PeerFailure(!all[r].empty() && all[r][0] == 'I', static_cast<int>(r), all[r].empty() ? std::string("(no message)") : all[r].substr(1));
  for (auto& s : all) s.erase(0, 1);
  return all;
}

void Ranks::announce_failure(bool input_error, std::string_view message) const {
  if (size() == 1) return;
  std::string framed(input_error ? "I" : "E");
  framed.append(message);
  (void)exchange(framed);
}

std::vector<long double> all_min(const Ranks& ranks, std::vector<long double> mine) {
  return all_reduce(ranks, std::move(mine), [](long double a, long double b) { return std::min(a, b); });
}

std::vector<long double> all_max(const Ranks& ranks, std::vector<long double> mine) {
  return all_reduce(ranks, std::move(mine), [](long double a, long double b) { return std::max(a, b); });
}

}  // namespace mfv::verify
