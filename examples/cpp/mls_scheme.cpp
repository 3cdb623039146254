// A scheme written in C++ against MFVerify's Scheme interface (the C++ route), registered with
// the runner and checked by the default suite: linear moving least squares (MLS).
//
//   minimise sum_j V_j W_ij (f_j - a - b . r_j)^2  over a, b      (r_j = x_j - x_i)
//   value = a, gradient = b; both reproduce linear fields exactly (claims: 1, 1)
//
// MLS is not one of the built-ins: the suite derives its tests from the claims alone. Build it
// against the installed package (examples/CMakeLists.txt) or in the tree (tests/plugins), run:
//   mls_scheme [SUITE]     exit 0 when every check passes
#include "mfv/schemes/probe.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <Eigen/Dense>

#include <cstdio>
#include <exception>
#include <memory>

namespace {

template <int Dim>
class Mls final : public mfv::Scheme<Dim, mfv::Real> {
 public:
  std::string name() const override { return "mls1"; }
  // value and gradient, canonical order (value, d_x, d_y, d_z)
  std::vector<mfv::Output<Dim>> outputs() const override { return mfv::derivative_outputs<Dim>(mfv::taylor_basis<Dim>(1)); }
  int claimed_degree(const mfv::Output<Dim>&) const override { return 1; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 0; }  // uses W only

  mfv::Diagnostics<mfv::Real> evaluate(const mfv::SchemeInput<Dim, mfv::Real>& in,
                                       std::span<mfv::Real> out) const override {
    const auto& st = in.stencil;
    using Mat = Eigen::Matrix<mfv::Real, Dim + 1, Dim + 1>;
    using V = Eigen::Matrix<mfv::Real, Dim + 1, 1>;
    Mat m = Mat::Zero();
    V rhs = V::Zero();
    for (std::size_t k = 0; k < st.size(); ++k) {
      V p;
      p[0] = 1;
      for (int a = 0; a < Dim; ++a) p[1 + a] = st.rho[k][a];  // r / h: the scaled basis
      const mfv::Real w = st.volume[k] * st.psi(k, 0);
      m += w * p * p.transpose();
      rhs += w * in.field[st.j[k]] * p;
    }
    mfv::Diagnostics<mfv::Real> d;
    const Eigen::FullPivLU<Mat> lu(m);
    if (!lu.isInvertible()) {
      d.status = mfv::SolveStatus::singular;
      return d;
    }
    const Mat inv = lu.inverse();
    d.cond = m.cwiseAbs().colwise().sum().maxCoeff() * inv.cwiseAbs().colwise().sum().maxCoeff();
    const V c = lu.solve(rhs);
    out[0] = c[0];
    for (int a = 0; a < Dim; ++a) out[static_cast<std::size_t>(1 + a)] = c[1 + a] / st.h;  // unscale
    return d;
  }
  mfv::Diagnostics<mfv::Real> weights(const mfv::Stencil<Dim, mfv::Real>& st,
                                      mfv::Weights<Dim, mfv::Real>& w) const override {
    return mfv::probe_weights(*this, st, w);
  }
};

}  // namespace

int main(int argc, char** argv) {
  try {
    mfv::verify::SchemeFactory f;
    f.d1 = [] { return std::make_unique<Mls<1>>(); };
    f.d2 = [] { return std::make_unique<Mls<2>>(); };
    f.d3 = [] { return std::make_unique<Mls<3>>(); };
    mfv::verify::register_scheme("mls1", f);
    auto suite = mfv::verify::load_suite(argc > 1 ? argv[1] : MFV_DEFAULT_SUITE);
    mfv::verify::adopt_schemes(suite, {"mls1"}, false);
    const auto result = mfv::verify::run_suite(suite, {});
    std::fputs(mfv::verify::console_summary(result).c_str(), stdout);
    return mfv::verify::exit_code(result);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mls_scheme: %s\n", e.what());
    return 2;
  }
}
