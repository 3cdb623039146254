#include "mfv/schemes/operator.hpp"

#include "mfv/core/error.hpp"

#include "pair_schemes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mfv {

std::vector<std::string> operator_names() { return {"derivatives", "gradient", "laplacian", "divergence", "curl"}; }

Operator parse_operator(std::string_view word) {
  static const Operator all[] = {Operator::derivatives, Operator::gradient, Operator::laplacian, Operator::divergence, Operator::curl};
  for (const Operator op : all)
    if (word == to_string(op)) return op;
  std::string known;
  for (const auto& n : operator_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown operator '" + std::string(word) + "' (known: " + known + ")");
}

const char* to_string(Operator op) {
  switch (op) {
    case Operator::derivatives: return "derivatives";
    case Operator::gradient: return "gradient";
    case Operator::laplacian: return "laplacian";
    case Operator::divergence: return "divergence";
    case Operator::curl: return "curl";
  }
  return "?";
}

std::string operator_needs(Operator op) {
  switch (op) {
    case Operator::derivatives: return {};
    case Operator::laplacian: return "a Laplacian output or the pure second derivatives";
    default: return "the first derivatives";
  }
}

int operator_components(Operator op, int dim) { return op == Operator::divergence || op == Operator::curl ? dim : 1; }

namespace {

template <int Dim>
std::string listed(const std::vector<Output<Dim>>& outputs) {
  std::string s;
  for (const auto& o : outputs) s += (s.empty() ? "" : ", ") + o.name;
  return s.empty() ? "nothing" : s;
}

}  // namespace

template <int Dim>
std::vector<OperatorColumn> operator_columns(const std::string& scheme, const std::vector<Output<Dim>>& outputs, Operator op) {
  const auto find = [&](const Output<Dim>& o) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < outputs.size(); ++k)
      if (outputs[k] == o) return k;
    return std::nullopt;
  };
  const auto lacks = [&](const std::string& what) {
    return UnsupportedError("scheme " + scheme + " does not offer the " + to_string(op) + " in " + std::to_string(Dim) +
                            "D: it needs " + what + ", the scheme outputs " + listed<Dim>(outputs));
  };
  // The first derivatives D_c, all of them or an error.
  const auto gradient = [&] {
    std::vector<std::size_t> g;
    for (int c = 0; c < Dim; ++c) {
      const auto k = find(Output<Dim>(axis_index<Dim>(c, 1)));
      if (!k) throw lacks(operator_needs(op));
      g.push_back(*k);
    }
    return g;
  };
  std::vector<OperatorColumn> cols;
  switch (op) {
    case Operator::derivatives:
      for (std::size_t k = 0; k < outputs.size(); ++k) cols.push_back({outputs[k].name, {{0, k, 1}}});
      break;
    case Operator::gradient: {
      const auto g = gradient();
      for (int c = 0; c < Dim; ++c) cols.push_back({outputs[g[static_cast<std::size_t>(c)]].name, {{0, g[static_cast<std::size_t>(c)], 1}}});
      break;
    }
    case Operator::laplacian: {
      if (const auto k = find(laplacian_output<Dim>())) {
        cols.push_back({"lap", {{0, *k, 1}}});
        break;
      }
      OperatorColumn lap{"lap", {}};
      for (int c = 0; c < Dim; ++c) {
        const auto k = find(Output<Dim>(axis_index<Dim>(c, 2)));
        if (!k) throw lacks(operator_needs(op));
        lap.terms.push_back({0, *k, 1});
      }
      cols.push_back(lap);
      break;
    }
    case Operator::divergence: {
      const auto g = gradient();
      OperatorColumn div{"div", {}};
      for (int c = 0; c < Dim; ++c) div.terms.push_back({c, g[static_cast<std::size_t>(c)], 1});
      cols.push_back(div);
      break;
    }
    case Operator::curl: {
      if (Dim == 1) throw UnsupportedError("the curl needs two or three dimensions (the particles are 1D)");
      const auto g = gradient();
      // curl_a = D_b u_c - D_c u_b for (a, b, c) cyclic; in 2D only the z component.
      const auto term = [&](int derivative, int component, int sign) {
        return OperatorColumn::Term{component, g[static_cast<std::size_t>(derivative)], sign};
      };
      if (Dim == 2) {
        cols.push_back({"curl", {term(0, 1, 1), term(1, 0, -1)}});
      } else {
        cols.push_back({"curl_x", {term(1, 2, 1), term(2, 1, -1)}});
        cols.push_back({"curl_y", {term(2, 0, 1), term(0, 2, -1)}});
        cols.push_back({"curl_z", {term(0, 1, 1), term(1, 0, -1)}});
      }
      break;
    }
  }
  return cols;
}

template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_operator_scheme(std::string_view name, Operator op) {
  if (separate_operator_scheme(name, op)) return make_sph_laplacian<Dim, Scalar>();
  return make_scheme<Dim, Scalar>(name);
}

template <int Dim>
std::vector<std::string> operator_column_names(Operator op) {
  if (op == Operator::derivatives || (op == Operator::curl && Dim == 1)) return {};
  std::vector<Output<Dim>> outputs;  // what the operators read: the first and pure second derivatives
  for (int c = 0; c < Dim; ++c) outputs.emplace_back(axis_index<Dim>(c, 1));
  for (int c = 0; c < Dim; ++c) outputs.emplace_back(axis_index<Dim>(c, 2));
  std::vector<std::string> names;
  for (const auto& q : operator_columns<Dim>("", outputs, op)) names.push_back(q.name);
  return names;
}

bool separate_operator_scheme(std::string_view name, Operator op) { return name == "sph" && op == Operator::laplacian; }

int column_components(const std::vector<OperatorColumn>& columns) {
  int n = 1;
  for (const auto& c : columns)
    for (const auto& t : c.terms) n = std::max(n, t.component + 1);
  return n;
}

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> combine_operator(const std::vector<OperatorColumn>& columns,
                                         const std::vector<Evaluation<Dim, Scalar>>& per) {
  if (per.empty() || static_cast<int>(per.size()) < column_components(columns))
    throw std::invalid_argument("combine_operator: fewer evaluations than components");
  Evaluation<Dim, Scalar> out;
  for (const auto& c : columns) out.outputs.push_back(Output<Dim>(c.name, {}));
  out.targets = per.front().targets;
  out.diagnostics = per.front().diagnostics;
  const std::size_t n_t = out.targets.size(), n_q = columns.size();
  for (const auto& ev : per)
    if (ev.targets != out.targets) throw std::invalid_argument("combine_operator: the evaluations have other targets");
  out.values.assign(n_t * n_q, std::numeric_limits<Scalar>::quiet_NaN());
  for (std::size_t t = 0; t < n_t; ++t) {
    for (const auto& ev : per) out.diagnostics[t].status = std::max(out.diagnostics[t].status, ev.diagnostics[t].status);
    for (std::size_t q = 0; q < n_q; ++q) {
      Scalar s = 0;
      for (const auto& term : columns[q].terms)
        s += static_cast<Scalar>(term.coefficient) * per[static_cast<std::size_t>(term.component)].value(t, term.output);
      out.values[t * n_q + q] = s;
    }
  }
  return out;
}

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_operator(const Scheme<Dim, Scalar>& scheme, const std::vector<OperatorColumn>& columns,
                                          const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                                          const Kernel& kernel, Scalar h, const std::vector<std::string>& fields,
                                          const EvaluationRequest& request, Scalar cond_max) {
  const int n_components = column_components(columns);
  if (static_cast<int>(fields.size()) != n_components)
    throw InputError("the operator takes " + std::to_string(n_components) + " field column" + (n_components == 1 ? "" : "s") +
                     " (one per component), " + std::to_string(fields.size()) + " given");
  for (const auto& f : fields)
    if (!particles.find_field(f)) throw InputError("field column '" + f + "' is not in the particle set");
  std::vector<Evaluation<Dim, Scalar>> per;
  for (const auto& f : fields) {
    EvaluationRequest r = request;
    r.field = f;
    per.push_back(evaluate(scheme, particles, neighbors, kernel, h, r, cond_max));
  }
  return combine_operator(columns, per);
}

#define MFV_INSTANTIATE_DIM(D)                                                                                       \
  template std::vector<OperatorColumn> operator_columns<D>(const std::string&, const std::vector<Output<D>>&, Operator); \
  template std::vector<std::string> operator_column_names<D>(Operator);
#define MFV_INSTANTIATE(D, S)                                                                                              \
  template std::unique_ptr<Scheme<D, S>> make_operator_scheme<D, S>(std::string_view, Operator);                           \
  template Evaluation<D, S> combine_operator<D, S>(const std::vector<OperatorColumn>&, const std::vector<Evaluation<D, S>>&); \
  template Evaluation<D, S> evaluate_operator<D, S>(const Scheme<D, S>&, const std::vector<OperatorColumn>&,                  \
                                                    const ParticleSet<D, S>&, const NeighborLists&, const Kernel&, S,         \
                                                    const std::vector<std::string>&, const EvaluationRequest&, S);
MFV_INSTANTIATE_DIM(1)
MFV_INSTANTIATE_DIM(2)
MFV_INSTANTIATE_DIM(3)
MFV_INSTANTIATE(1, double)
MFV_INSTANTIATE(2, double)
MFV_INSTANTIATE(3, double)
MFV_INSTANTIATE(1, long double)
MFV_INSTANTIATE(2, long double)
MFV_INSTANTIATE(3, long double)
#undef MFV_INSTANTIATE
#undef MFV_INSTANTIATE_DIM

}  // namespace mfv
