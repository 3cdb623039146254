#include "mfv/verify/checks/claims.hpp"

#include "mfv/core/error.hpp"

#include <algorithm>
#include <limits>
#include <optional>

namespace mfv::verify {

namespace {

/// The columns of every operator other than the derivatives in Dim.
template <int Dim>
std::vector<std::string> operator_column_names() {
  std::vector<std::string> names;
  for (const auto op : {Operator::laplacian, Operator::divergence, Operator::curl}) {
    const auto n = operator_column_names<Dim>(op);
    names.insert(names.end(), n.begin(), n.end());
  }
  return names;
}

template <int Dim>
std::string operator_column_list() {
  std::string s;
  for (const auto& n : operator_column_names<Dim>()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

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
    if (!found && !is_operator_column<Dim>(name))
      throw InputError("scheme '" + spec->name + "': claims: '" + name + "' is neither an output of the scheme in " +
                       std::to_string(Dim) + "D nor an operator's column (" + operator_column_list<Dim>() + ")");
  }
  if (spec->piecewise) c.piecewise = *spec->piecewise;
  return c;
}

template <int Dim>
Claims<Dim> column_claims(const std::vector<OperatorColumn>& columns, const Scheme<Dim, Real>& scheme, const SchemeSpec* spec) {
  const auto outputs = scheme.outputs();
  const auto claimed = [&](const std::string& name) -> std::optional<int> {
    if (!spec) return std::nullopt;
    const auto it = spec->claims.find(name);
    return it == spec->claims.end() ? std::nullopt : std::optional(it->second);
  };
  Claims<Dim> c;
  c.piecewise = spec && spec->piecewise ? *spec->piecewise : scheme.piecewise_by_side();
  for (const auto& q : columns) {
    int degree = q.terms.empty() ? -1 : std::numeric_limits<int>::max();
    for (const auto& t : q.terms) {
      const auto& o = outputs[t.output];
      degree = std::min(degree, claimed(o.name).value_or(scheme.claimed_degree(o)));
    }
    c.degree.push_back(claimed(q.name).value_or(degree));
  }
  return c;
}

template <int Dim>
bool is_operator_column(const std::string& name) {
  for (const auto& n : operator_column_names<Dim>())
    if (n == name) return true;
  return false;
}

template Claims<1> claims_of<1>(const Scheme<1, Real>&, const SchemeSpec*);
template Claims<2> claims_of<2>(const Scheme<2, Real>&, const SchemeSpec*);
template Claims<3> claims_of<3>(const Scheme<3, Real>&, const SchemeSpec*);
template Claims<1> column_claims<1>(const std::vector<OperatorColumn>&, const Scheme<1, Real>&, const SchemeSpec*);
template Claims<2> column_claims<2>(const std::vector<OperatorColumn>&, const Scheme<2, Real>&, const SchemeSpec*);
template Claims<3> column_claims<3>(const std::vector<OperatorColumn>&, const Scheme<3, Real>&, const SchemeSpec*);
template bool is_operator_column<1>(const std::string&);
template bool is_operator_column<2>(const std::string&);
template bool is_operator_column<3>(const std::string&);

}  // namespace mfv::verify
