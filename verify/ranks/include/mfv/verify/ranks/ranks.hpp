// The processes a command is spread over: one (the serial build, or mpiexec -n 1) or the ranks
// of MPI_COMM_WORLD (-DMFV_MPI=ON). Only all_gather crosses ranks; everything distributed is
// built on it, so that the serial build and every rank count run the same code.
//
// Failure on one rank ends every rank: a rank that throws announces the error in place of its
// next collective (announce_failure, from main), and every rank's all_gather that meets the
// announcement throws PeerFailure with it. The contract that makes this hang-free: without
// failures every rank makes the same sequence of collectives, and a distributed command ends with
// agree().
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mfv::verify {

/// The failure of another rank, met in a collective.
class PeerFailure : public std::runtime_error {
 public:
  PeerFailure(bool is_input_error, int failed_rank, const std::string& message)
      : std::runtime_error(message), input_error(is_input_error), rank(failed_rank) {}
  bool input_error;  ///< an InputError (exit 2) rather than an internal error
  int rank;
};

class Ranks {
 public:
  virtual ~Ranks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool root() const { return rank() == 0; }

  /// Collective: every rank's bytes, in rank order, on every rank. Throws PeerFailure if a rank
  /// announced a failure instead (the lowest such rank's).
  std::vector<std::string> all_gather(std::string_view mine) const;
  /// Collective: returns when every rank got here; PeerFailure as all_gather.
  void agree() const { (void)all_gather({}); }
  /// This rank's part of the collective the others are in, after it failed (no-op on one rank).
  void announce_failure(bool input_error, std::string_view message) const;

 protected:
  /// The transport: every rank's bytes in rank order.
  virtual std::vector<std::string> exchange(std::string_view mine) const = 0;
};

/// One process: rank 0 of 1.
const Ranks& serial_ranks();

/// The ranks of this process (serial_ranks() unless set_process_ranks was called, as the MPI
/// build's main does).
const Ranks& process_ranks();
void set_process_ranks(std::unique_ptr<Ranks> ranks);

/// Collective: the smallest / largest of every rank's values, element by element (exact: the
/// result does not depend on the order of the ranks).
std::vector<long double> all_min(const Ranks& ranks, std::vector<long double> mine);
std::vector<long double> all_max(const Ranks& ranks, std::vector<long double> mine);

}  // namespace mfv::verify
