#include "mfv/verify/checks/decomposition.hpp"

#include "mfv/core/format.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/studies/decomposition.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>

namespace mfv::verify {

template <int Dim>
std::vector<CheckResult> decomposition_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims,
                                             const DecompositionCheck& check) {
  const std::string uid = unit_id("decomposition", s.spec.name, s.kernel.name(), scheme.name());
  if (s.spec.generator != "lattice")
    return {error_result(uid, "decomposition", "a decomposition needs a lattice case (its cells are the domain)")};
  // The lattice's cells: [-dx/2, (n - 1) dx + dx/2] per axis (graded: the first and last cells).
  const auto [lo, hi] = cell_box<Dim>(s.particles);
  const auto targets = sample_particles(s, check.sample);
  int degree_of_field = -1;
  {
    const auto p = reference_field<Dim>(check.field);
    degree_of_field = p.degree();
  }
  std::unique_ptr<geometry::Interface<Dim>> iface = s.spec.interface ? make_interface<Dim>(*s.spec.interface) : nullptr;
  const auto h_field = case_smoothing_field<Dim>(s.spec, s.h, s.smoothing.mode);
  const auto rows = decompose<Dim>(s.particles, scheme.name(), s.kernel.name(), s.smoothing, lo, hi, iface.get(), check.field, targets,
                                   {1e-11, 1e-12}, h_field ? &*h_field : nullptr);
  const auto outputs = scheme.outputs();
  std::map<std::string, CheckResult> by_class;
  std::map<std::string, std::set<Index>> particles_of;
  for (const auto& r : rows) particles_of[to_string(r.particle_class)].insert(r.particle);
  for (const auto& r : rows) {
    const std::string cls = to_string(r.particle_class);
    auto& c = by_class[cls];
    if (c.id.empty()) {
      c.type = "decomposition";
      c.case_name = s.spec.name;
      c.kernel = s.kernel.name();
      c.scheme = scheme.name();
      c.particle_class = cls;
      c.dimension = Dim;
      c.id = uid + "/" + cls;
      c.n_particles = particles_of[cls].size();
    }
    if (r.status != "ok") {
      if (r.status.rfind("quadrature", 0) == 0 || r.status.rfind("continuous", 0) == 0) {
        c.status = CheckStatus::error;
        if (c.message.empty()) c.message = fmt::format("particle {}: {}", r.particle, r.status);
      } else {
        ++c.n_not_evaluated;
      }
      continue;
    }
    std::size_t o = 0;
    while (o < outputs.size() && outputs[o].name != r.output) ++o;
    const double scale = std::pow(static_cast<double>(s.h), outputs[o].order());
    // Where the claim covers the field, both errors must vanish: the continuous form to the
    // quadrature's tolerance, the discrete one to round-off (1e-8 on h^|a| D^a f covers both).
    // Only there is there a tolerance, and a worst error / tolerance.
    if (degree_of_field <= claims.for_class(o, r.particle_class)) {
      const double allowed = 1e-8 * (1 + std::fabs(static_cast<double>(r.exact)) * scale);
      c.worst_ratio = std::max(c.worst_ratio, std::max(std::fabs(r.smoothing), std::fabs(r.discretisation)) * scale / allowed);
      if ((std::fabs(r.smoothing) * scale > allowed || std::fabs(r.discretisation) * scale > allowed) && c.status == CheckStatus::pass) {
        c.status = CheckStatus::fail;
        c.message = fmt::format("particle {} {}: the scheme claims degree {} but the smoothing error is {} and the "
                                "discretisation error {}", r.particle, r.output, claims.for_class(o, r.particle_class),
                                format_significant(r.smoothing, 3), format_significant(r.discretisation, 3));
      }
    }
  }
  // Report the largest errors per class in the message of passing checks.
  std::vector<CheckResult> out;
  for (auto& [cls, c] : by_class) {
    double sm = 0, di = 0;
    for (const auto& r : rows)
      if (to_string(r.particle_class) == cls && r.status == "ok") {
        sm = std::max(sm, std::fabs(r.smoothing));
        di = std::max(di, std::fabs(r.discretisation));
      }
    if (c.status == CheckStatus::pass)
      c.message = fmt::format("max |smoothing| {}, max |discretisation| {} over {} particles", format_significant(sm, 3),
                              format_significant(di, 3), c.n_particles);
    out.push_back(c);
  }
  return out;
}

template std::vector<CheckResult> decomposition_check<1>(const Setup<1>&, const Scheme<1, Real>&, const Claims<1>&, const DecompositionCheck&);
template std::vector<CheckResult> decomposition_check<2>(const Setup<2>&, const Scheme<2, Real>&, const Claims<2>&, const DecompositionCheck&);
template std::vector<CheckResult> decomposition_check<3>(const Setup<3>&, const Scheme<3, Real>&, const Claims<3>&, const DecompositionCheck&);

}  // namespace mfv::verify
