// `mfverify oracle`: every stored reference value of a suite recomputed by the independent
// 50-digit twin (mfv/oracle/twin.hpp).
#pragma once

#include "mfv/verify/suite/suite.hpp"

#include <string>

namespace mfv::verify {

/// Recomputes every stored reference value of the suite with the 50-digit twin and reports how
/// many significant digits each stored long double holds and which values lie outside their own
/// tolerance ("OUTSIDE TOLERANCE" lines). Returns the report; min_digits gets the fewest digits
/// found.
std::string oracle_report(const Suite& suite, double& min_digits);

}  // namespace mfv::verify
