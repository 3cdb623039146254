#include "mfv/kernels/kernel.hpp"

#include "mfv/core/error.hpp"

namespace mfv {

Kernel Kernel::from_name(std::string_view name) {
  if (name == kernels::CubicSpline::name) return Kernel(kernels::CubicSpline{});
  if (name == kernels::QuinticSpline::name) return Kernel(kernels::QuinticSpline{});
  if (name == kernels::WendlandC2::name) return Kernel(kernels::WendlandC2{});
  if (name == kernels::WendlandC4::name) return Kernel(kernels::WendlandC4{});
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown kernel '" + std::string(name) + "' (known: " + known + ")");
}

std::vector<std::string> Kernel::names() {
  return {kernels::CubicSpline::name, kernels::QuinticSpline::name, kernels::WendlandC2::name,
          kernels::WendlandC4::name};
}

std::string Kernel::name() const {
  return visit([](auto k) { return std::string(decltype(k)::name); });
}

int Kernel::support() const {
  return visit([](auto k) { return decltype(k)::support; });
}

int Kernel::smoothness() const {
  return visit([](auto k) { return decltype(k)::smoothness; });
}

std::vector<int> Kernel::knots() const {
  return visit([](auto k) {
    std::vector<int> q;
    for (int i = 1; i <= decltype(k)::n_knots; ++i) q.push_back(i);
    return q;
  });
}

template <int Dim, typename S>
S Kernel::value(const Vec<Dim, S>& r, S h) const {
  return visit([&](auto k) {
    using P = decltype(k);
    const S q = r.norm() / h;
    if (!(q < S(P::support))) return S(0);
    return P::template normalisation<Dim, S>() / std::pow(h, Dim) *
           P::template profile<Dim, S>(q).w;
  });
}

template <int Dim, typename S>
std::vector<S> Kernel::derivatives(const Vec<Dim, S>& r, S h, int max_order) const {
  std::vector<S> out(static_cast<std::size_t>(n_taylor_terms(Dim, max_order)));
  visit([&](auto k) {
    using P = decltype(k);
    kernels::derivative_table<P, Dim, S>(Vec<Dim, S>(r / h), max_order, out);
  });
  const S norm = normalisation<Dim, S>() / std::pow(h, Dim);
  const auto basis = taylor_basis<Dim>(max_order);
  for (std::size_t t = 0; t < out.size(); ++t)
    out[t] *= norm / std::pow(h, degree<Dim>(basis[t]));
  return out;
}

template double Kernel::value<1, double>(const Vec<1, double>&, double) const;
template double Kernel::value<2, double>(const Vec<2, double>&, double) const;
template double Kernel::value<3, double>(const Vec<3, double>&, double) const;
template long double Kernel::value<1, long double>(const Vec<1, long double>&, long double) const;
template long double Kernel::value<2, long double>(const Vec<2, long double>&, long double) const;
template long double Kernel::value<3, long double>(const Vec<3, long double>&, long double) const;
template std::vector<double> Kernel::derivatives<1, double>(const Vec<1, double>&, double, int) const;
template std::vector<double> Kernel::derivatives<2, double>(const Vec<2, double>&, double, int) const;
template std::vector<double> Kernel::derivatives<3, double>(const Vec<3, double>&, double, int) const;
template std::vector<long double> Kernel::derivatives<1, long double>(const Vec<1, long double>&, long double, int) const;
template std::vector<long double> Kernel::derivatives<2, long double>(const Vec<2, long double>&, long double, int) const;
template std::vector<long double> Kernel::derivatives<3, long double>(const Vec<3, long double>&, long double, int) const;

}  // namespace mfv
