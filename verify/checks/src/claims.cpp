#include "mfv/verify/checks/claims.hpp"

#include "mfv/core/error.hpp"

namespace mfv::verify {

template <int Dim>
Claims<Dim> claims_of(const Scheme<Dim, Real>& scheme, const SchemeSpec* spec) {
  Claims<Dim> c;
  const auto outputs = scheme.outputs();
  for (const auto& a : outputs) c.degree.push_back(scheme.claimed_degree(a));
  c.piecewise = scheme.piecewise_by_side();
  if (!spec) return c;
  for (const auto& [name, degree] : spec->claims) {
    bool found = false;
    for (std::size_t o = 0; o < outputs.size(); ++o)
      if (outputs[o].name == name) {
        c.degree[o] = degree;
        found = true;
      }
    if (!found)
      throw InputError("scheme '" + spec->name + "': claims: '" + name + "' is not an output of the scheme in " +
                       std::to_string(Dim) + "D");
  }
  if (spec->piecewise) c.piecewise = *spec->piecewise;
  return c;
}

template Claims<1> claims_of<1>(const Scheme<1, Real>&, const SchemeSpec*);
template Claims<2> claims_of<2>(const Scheme<2, Real>&, const SchemeSpec*);
template Claims<3> claims_of<3>(const Scheme<3, Real>&, const SchemeSpec*);

}  // namespace mfv::verify
