#include "mfv/verify/ranks/mpi.hpp"

#include "mfv/verify/ranks/ranks.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>

namespace mfv::verify {

namespace {

class World final : public Ranks {
 public:
  World() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }


 protected:
  std::vector<std::string> exchange(std::string_view mine) const override {
    if (mine.size() > static_cast<std::size_t>(INT32_MAX)) throw std::length_error("all_gather: more than 2^31 bytes from one rank");
    const int n = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    long total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += counts[static_cast<std::size_t>(r)];
      if (total > INT32_MAX) throw std::length_error("all_gather: more than 2^31 bytes in all");
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (int r = 0; r < size_; ++r)
      out.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                               static_cast<std::size_t>(counts[static_cast<std::size_t>(r)])));
    return out;
  }

 private:
  int rank_ = 0, size_ = 1;
};

/// Started by mpiexec (Open MPI's, or a PMI launcher such as Slurm's srun or MPICH's Hydra): a
/// process started directly stays one serial rank and never initialises MPI (a singleton
/// MPI_Init can start daemons, which a plain command must not).
bool launched_by_mpiexec() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) : active_(launched_by_mpiexec()) {
  if (!active_) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // OpenMP threads inside a rank make no MPI calls
  set_process_ranks(std::make_unique<World>());
}

MpiSession::~MpiSession() {
  if (!active_) return;
  set_process_ranks(nullptr);
  MPI_Finalize();
}

}  // namespace mfv::verify
