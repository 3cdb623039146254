// `mfverify oracle`: the stored references against the 50-digit twin.
#include "mfv/verify/references/oracle_report.hpp"

#include "mfv/core/format.hpp"
#include "mfv/oracle/twin.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/references/reference_file.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <map>
#include <set>

namespace mfv::verify {

namespace {

/// The stored values of one reference check on one case against the twin.
template <int Dim>
void oracle_case(const Suite& suite, const ReferenceCheck& check, const CaseSpec& spec,
                 const std::map<std::string, const ReferenceEntry*>& stored, std::string& report, double& min_digits,
                 std::size_t& n_compared, std::size_t& n_outside) {
  const auto interface = spec.interface ? make_interface<Dim>(*spec.interface) : nullptr;
  const auto base = case_particles<Dim>(spec, interface.get());
  for (const auto& kernel_name : spec.kernels) {
    const auto setup = make_setup<Dim>(spec, base, kernel_name, interface.get());
    auto particles = setup.particles;
    sample_field(particles, "f", reference_field<Dim>(check.field), true);
    oracle::TwinParticles<Dim> twin;
    const auto prior_names = prior_gradient_columns<Dim>("f");
    for (std::size_t j = 0; j < particles.size(); ++j) {
      std::array<oracle::Float50, Dim> x, g;
      for (int a = 0; a < Dim; ++a) {
        x[static_cast<std::size_t>(a)] = particles.positions[j][a];
        g[static_cast<std::size_t>(a)] = particles.field(prior_names[static_cast<std::size_t>(a)])[j];
      }
      twin.x.push_back(x);
      twin.prior.push_back(g);
      twin.volume.push_back(particles.volumes[j]);
      twin.side.push_back(particles.sides[j]);
      twin.f.push_back(particles.field("f")[j]);
      if (setup.smoothing.per_particle) twin.h.push_back(particles.h[j]);
    }
    auto targets = sample_particles(setup, check.sample);
    for (const long p : check.particles)
      if (p < static_cast<long>(particles.size()) && std::find(targets.begin(), targets.end(), static_cast<Index>(p)) == targets.end())
        targets.push_back(static_cast<Index>(p));
    for (const auto& sc : suite.schemes) {
      if (!any_glob(check.schemes, sc.name)) continue;
      const std::string unit = "reference/" + spec.name + "/" + kernel_name + "/" + sc.name;
      // The twin knows the built-ins; a scheme of one's own is compared with the twin of the
      // built-in it claims to equal, and skipped (said so) when it claims none.
      const std::string twin_of = user_scheme(sc.name) ? same_as_of(sc.name) : sc.name;
      if (twin_of.empty()) {
        report += fmt::format("{}: skipped: no 50-digit twin of a scheme of your own that claims to equal no built-in\n", unit);
        continue;
      }
      const auto scheme = find_scheme<Dim>(sc.name);
      if (!scheme || scheme->kernel_order() > setup.kernel.smoothness()) continue;
      const auto outputs = scheme->outputs();
      double unit_min = 100;
      std::size_t unit_n = 0;
      for (const Index i : targets) {
        auto st = setup.smoothing.per_particle
                      ? oracle::twin_stencil_variable<Dim>(kernel_name, twin, to_string(setup.smoothing.mode), i)
                      : oracle::twin_stencil<Dim>(kernel_name, twin, oracle::Float50(setup.h), i);
        // Neighbours the interface blocks (visibility) are geometry, decided exactly: the twin
        // drops those the case's lists dropped.
        if (!setup.blocked.empty()) {
          const auto kept = setup.neighbors.of(i);
          std::erase_if(st.nb, [&](const auto& e) { return !std::binary_search(kept.begin(), kept.end(), static_cast<Index>(e.j)); });
        }
        const auto tw = oracle::twin_evaluate<Dim>(twin_of, st, twin, oracle::Float50(h_of(setup, i)));
        for (std::size_t o = 0; o < outputs.size(); ++o) {
          const std::string id = reference_entry_id(unit, static_cast<long>(i), outputs[o].name);
          const auto it = stored.find(id);
          if (it == stored.end() || it->second->status != "ok" || tw.singular) continue;
          const oracle::Float50 diff = boost::multiprecision::abs(oracle::Float50(it->second->value) - tw.value[o]);
          const oracle::Float50 mag = std::max(boost::multiprecision::abs(tw.value[o]), tw.scale[o]);
          const double digits = diff == 0 ? 40.0 : static_cast<double>(-boost::multiprecision::log10(diff / mag));
          unit_min = std::min(unit_min, digits);
          min_digits = std::min(min_digits, digits);
          ++unit_n;
          ++n_compared;
          if (diff > oracle::Float50(it->second->tolerance)) {
            ++n_outside;
            report += fmt::format("  OUTSIDE TOLERANCE {}: stored {}, 50-digit value {}, tolerance {}\n", id,
                                  format_roundtrip(it->second->value), tw.value[o].str(25), format_significant(it->second->tolerance, 3));
          }
        }
      }
      if (unit_n > 0)
        report += fmt::format("{}: {} values, at least {:.1f} correct significant digits{}\n", unit, unit_n, unit_min,
                              twin_of == sc.name ? std::string() : " (against the twin of " + twin_of + ", which it claims to equal)");
    }
  }
}

}  // namespace

std::string oracle_report(const Suite& suite, double& min_digits) {
  std::string report;
  min_digits = 100;
  std::size_t n_compared = 0, n_outside = 0, n_stored = 0;
  std::map<std::string, ReferenceFile> files;
  std::set<std::string> continuous_files;
  for (const auto& spec_of_check : suite.checks) {
    const auto* reference = std::get_if<ReferenceCheck>(&spec_of_check);
    if (!reference) continue;
    const ReferenceCheck& check = *reference;
    // Continuous forms are integrals by GSL in double: the twin has no 50-digit quadrature.
    if (check.continuous) {
      if (continuous_files.insert(check.file).second) {
        report += fmt::format("{}: continuous forms by quadrature: not recomputed (there is no 50-digit quadrature)\n", check.file);
      }
      continue;
    }
    if (!files.count(check.file)) {
      const auto& file = files[check.file] = read_reference_file(check.file);
      n_stored += static_cast<std::size_t>(
          std::count_if(file.entries.begin(), file.entries.end(), [](const ReferenceEntry& e) { return e.id.rfind("reference/", 0) == 0; }));
      report += fmt::format("{} (blessed {}, {}, long double {} bits):\n", check.file, file.date, file.compiler,
                            file.long_double_digits);
    }
    std::map<std::string, const ReferenceEntry*> stored;
    for (const auto& e : files[check.file].entries) stored[e.id] = &e;
    for (const auto& spec : suite.cases) {
      if (!any_glob(check.cases, spec.name)) continue;
      switch (case_dimension(spec)) {
        case 1: oracle_case<1>(suite, check, spec, stored, report, min_digits, n_compared, n_outside); break;
        case 2: oracle_case<2>(suite, check, spec, stored, report, min_digits, n_compared, n_outside); break;
        default: oracle_case<3>(suite, check, spec, stored, report, min_digits, n_compared, n_outside); break;
      }
    }
  }
  report += fmt::format("\noracle: {} of {} stored values recomputed in 50 digits; fewest correct digits {:.1f}; {} outside their tolerance\n",
                        n_compared, n_stored, n_compared ? min_digits : 0.0, n_outside);
  return report;
}

}  // namespace mfv::verify
