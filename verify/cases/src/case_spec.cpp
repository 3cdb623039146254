#include "mfv/verify/cases/case_spec.hpp"

namespace mfv::verify {

std::string FieldSpec::describe() const {
  if (!seed_function.empty()) return seed_function;
  if (!everywhere.empty()) return everywhere;
  std::string s;
  for (const auto& [side, p] : by_side) s += (s.empty() ? "" : "; ") + ("side " + std::to_string(side) + ": " + p);
  return s;
}

int InterfaceSpec::dimension() const {
  if (type == "halfspace") return static_cast<int>(normal.size());
  if (type == "sphere") return static_cast<int>(center.size());
  if (type == "polygon" || type == "crack") return 2;
  if (type == "mesh") return 3;
  return 0;
}

Real CaseSpec::h_for(int support) const {
  switch (h_rule) {
    case HRule::absolute: return h_value;
    case HRule::over_dx: return h_value * dx;
    case HRule::support_over_dx: return h_value * dx / static_cast<Real>(support);
  }
  return h_value;
}

}  // namespace mfv::verify
