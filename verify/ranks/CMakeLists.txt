# Ranks: the processes a command is spread over. The serial build is one rank; with -DMFV_MPI=ON
# the ranks of MPI_COMM_WORLD (mpi.cpp, the only translation unit that includes mpi.h).
mfv_verify_module(ranks SOURCES src/ranks.cpp)
if(MFV_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(mfv_verify_ranks PRIVATE src/mpi.cpp)
  target_link_libraries(mfv_verify_ranks PRIVATE MPI::MPI_CXX)
  target_compile_definitions(mfv_verify_ranks PUBLIC MFV_WITH_MPI)
endif()
