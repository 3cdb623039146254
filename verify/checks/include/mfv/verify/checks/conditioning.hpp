// The conditioning check: layouts whose condition numbers are known in closed form, placed on
// either side of each threshold of the solves, and the status each path must report with the
// default settings.
//
// The layout (2D, h = 1, unit volumes): particle 0 at the origin, two at (+-a, 0), two at
// (0, +-b). With the cubic kernel (q = |r| / h < 1 for all of them) cspm's gradient matrix
// B_cd = sum_j V_j (w'(q_j) / q_j) rho_c rho_d is diagonal, each rho_c rho_d with c != d being
// exactly 0, and with w'(q) / q = sigma (-2 + 1.5 q) on q < 1 its 1-norm condition number is
//   cond = a^2 (2 - 1.5 a) / (b^2 (2 - 1.5 b)),
// computed here from that formula alone (not by the library). b is chosen for each target:
// half and twice the ill-conditioning threshold cond_max = 1 / sqrt(eps) (expected ok, then
// ill-conditioned), half and twice the rank limit 1 / (Dim eps) of a pivoted LU at working
// precision (expected ill-conditioned, then singular); and without the (0, +-b) pair (B of rank
// 1: singular). Each is evaluated by the long double generic engine, the double generic engine
// and the double batch engine (the positions rounded to each scalar, the known condition number
// recomputed from the rounded ones). A path passes a target when it reports the expected status
// and, unless singular, the known condition number to the relative tolerance of the policy.
#pragma once

#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <vector>

namespace mfv::verify {

/// Ids "conditioning/<path>/<target>": path long-double, double-generic, double-batch; target
/// half-threshold, twice-threshold, half-rank-limit, twice-rank-limit, collinear.
std::vector<CheckResult> conditioning_checks(const Tolerance& tol);

}  // namespace mfv::verify
