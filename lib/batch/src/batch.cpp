// The batch loops' one translation unit: BatchGrid, evaluate_batch() and the packed cspm
// (mfv/batch/batch.hpp), their definitions in the internal headers below, instantiated here.
//
// One translation unit on purpose: the loops are measured, and GCC's inlining and register
// allocation depend on the whole unit (its size limits how far the inliner grows it). Split
// into several units, the row driver's candidate loop, BatchGrid's copy and the packed driver
// compiled to different code; as one unit they compile to the code of the single file they
// came from.
//
// Compiled with the batch module's flags (lib/batch/CMakeLists.txt): -fno-math-errno and
// -fno-trapping-math (and, with MFV_NATIVE, -march=native), so that square roots and selects
// compile to plain instructions; neither flag changes a result (no errno is read, no FP trap is
// enabled).
#include "simd.hpp"  // first: it includes the intrinsics before Eigen does

#include "evaluate.templates.hpp"
#include "grid.templates.hpp"
#include "packed.templates.hpp"

#include "mfv/batch/batch.hpp"

#include <string_view>

namespace mfv {

bool batch_supports(std::string_view scheme) { return scheme == "sph" || scheme == "shepard" || scheme == "cspm"; }

template class BatchGrid<1, double>;
template class BatchGrid<2, double>;
template class BatchGrid<3, double>;
template class BatchGrid<1, long double>;
template class BatchGrid<2, long double>;
template class BatchGrid<3, long double>;
template Evaluation<1, double> evaluate_batch<1, double>(std::string_view, const BatchGrid<1, double>&, std::span<const double>, const Kernel&, double, double, int);
template Evaluation<2, double> evaluate_batch<2, double>(std::string_view, const BatchGrid<2, double>&, std::span<const double>, const Kernel&, double, double, int);
template Evaluation<3, double> evaluate_batch<3, double>(std::string_view, const BatchGrid<3, double>&, std::span<const double>, const Kernel&, double, double, int);
template Evaluation<1, long double> evaluate_batch<1, long double>(std::string_view, const BatchGrid<1, long double>&, std::span<const long double>, const Kernel&, long double, long double, int);
template Evaluation<2, long double> evaluate_batch<2, long double>(std::string_view, const BatchGrid<2, long double>&, std::span<const long double>, const Kernel&, long double, long double, int);
template Evaluation<3, long double> evaluate_batch<3, long double>(std::string_view, const BatchGrid<3, long double>&, std::span<const long double>, const Kernel&, long double, long double, int);

template void evaluate_batch<1, double>(std::string_view, const BatchGrid<1, double>&, std::span<const double>, const Kernel&, double, double, Evaluation<1, double>&, int);
template void evaluate_batch<1, long double>(std::string_view, const BatchGrid<1, long double>&, std::span<const long double>, const Kernel&, long double, long double, Evaluation<1, long double>&, int);
template void evaluate_batch<2, double>(std::string_view, const BatchGrid<2, double>&, std::span<const double>, const Kernel&, double, double, Evaluation<2, double>&, int);
template void evaluate_batch<2, long double>(std::string_view, const BatchGrid<2, long double>&, std::span<const long double>, const Kernel&, long double, long double, Evaluation<2, long double>&, int);
template void evaluate_batch<3, double>(std::string_view, const BatchGrid<3, double>&, std::span<const double>, const Kernel&, double, double, Evaluation<3, double>&, int);
template void evaluate_batch<3, long double>(std::string_view, const BatchGrid<3, long double>&, std::span<const long double>, const Kernel&, long double, long double, Evaluation<3, long double>&, int);

template struct PackedNeighbors<1, double>;
template PackedNeighbors<1, double> pack_neighbors<1, double>(const ParticleSet<1, double>&, const NeighborLists&, double, std::span<const Index>, std::span<const double>);
template void evaluate_packed<1, double>(const PackedNeighbors<1, double>&, const Kernel&, double, double, Evaluation<1, double>&, int);
template struct PackedNeighbors<2, double>;
template PackedNeighbors<2, double> pack_neighbors<2, double>(const ParticleSet<2, double>&, const NeighborLists&, double, std::span<const Index>, std::span<const double>);
template void evaluate_packed<2, double>(const PackedNeighbors<2, double>&, const Kernel&, double, double, Evaluation<2, double>&, int);
template struct PackedNeighbors<3, double>;
template PackedNeighbors<3, double> pack_neighbors<3, double>(const ParticleSet<3, double>&, const NeighborLists&, double, std::span<const Index>, std::span<const double>);
template void evaluate_packed<3, double>(const PackedNeighbors<3, double>&, const Kernel&, double, double, Evaluation<3, double>&, int);
template struct PackedNeighbors<1, long double>;
template PackedNeighbors<1, long double> pack_neighbors<1, long double>(const ParticleSet<1, long double>&, const NeighborLists&, long double, std::span<const Index>, std::span<const long double>);
template void evaluate_packed<1, long double>(const PackedNeighbors<1, long double>&, const Kernel&, long double, long double, Evaluation<1, long double>&, int);
template struct PackedNeighbors<2, long double>;
template PackedNeighbors<2, long double> pack_neighbors<2, long double>(const ParticleSet<2, long double>&, const NeighborLists&, long double, std::span<const Index>, std::span<const long double>);
template void evaluate_packed<2, long double>(const PackedNeighbors<2, long double>&, const Kernel&, long double, long double, Evaluation<2, long double>&, int);
template struct PackedNeighbors<3, long double>;
template PackedNeighbors<3, long double> pack_neighbors<3, long double>(const ParticleSet<3, long double>&, const NeighborLists&, long double, std::span<const Index>, std::span<const long double>);
template void evaluate_packed<3, long double>(const PackedNeighbors<3, long double>&, const Kernel&, long double, long double, Evaluation<3, long double>&, int);

}  // namespace mfv
