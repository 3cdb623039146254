// MPI for the mfverify process (the -DMFV_MPI=ON build only).
#pragma once

namespace mfv::verify {

/// MPI_Init on construction, making process_ranks() the ranks of MPI_COMM_WORLD; MPI_Finalize on
/// destruction. One per process, in main. Only in a process an MPI launcher started (mpiexec,
/// srun): started directly, the process is one rank without MPI.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 private:
  bool active_;
};

}  // namespace mfv::verify
