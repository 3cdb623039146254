#include "mfv/verify/reports/convergence_report.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace mfv::verify {

namespace {

/// A number, or null where it is not one (NaN: an order not computable).
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

std::string study_json(const StudyResult& r, bool passed) {
  using nlohmann::json;
  json j;
  const auto& s = r.spec;
  j["format"] = "mfverify-converge-1";
  j["scheme"] = s.scheme;
  j["kernel"] = s.kernel;
  j["operator"] = to_string(s.op);
  j["dimension"] = r.dimension;
  j["case"] = s.base.name;
  j["fixed_h"] = s.fixed_h;
  j["band"] = s.band;
  j["perturbation"] = static_cast<double>(s.base.perturbation);
  j["seed"] = s.base.seed;
  j["count"] = s.base.count;  // per axis at level 0
  j["levels_requested"] = s.levels;
  j["grading"] = static_cast<double>(s.base.grading);
  if (s.base.h_per_particle) j["h_mode"] = to_string(s.base.h_mode);
  j["periodic"] = json::array();
  for (int a = 0; a < r.dimension; ++a)
    if (s.base.periodic[static_cast<std::size_t>(a)]) j["periodic"].push_back(std::string(1, "xyz"[a]));
  j["interface"] = s.base.interface.has_value();
  if (s.components.empty()) j["field"] = s.field.describe();
  for (const auto& c : s.components) j["components"].push_back(c.describe());
  j["outputs"] = r.outputs;
  j["output_degree"] = r.output_degree;
  json levels = json::array(), seconds = json::array();
  for (std::size_t l = 0; l < r.levels.size(); ++l) {
    const auto& lv = r.levels[l];
    json level{{"level", l}, {"particles", lv.n_particles}, {"dx", lv.dx}, {"h", lv.h}, {"bytes", lv.bytes},
               {"bytes_per_particle", lv.n_particles ? static_cast<double>(lv.bytes) / static_cast<double>(lv.n_particles) : 0.0}};
    for (const auto& [cls, norms] : lv.norms)
      for (std::size_t o = 0; o < norms.size(); ++o) {
        const auto& n = norms[o];
        level["norms"][to_string(cls)][r.outputs[o]] = json{{"linf", number(n.linf)}, {"l1", number(n.l1)}, {"l2", number(n.l2)},
                                                            {"floor", number(n.floor)}, {"particles", n.particles},
                                                            {"not_evaluated", n.not_evaluated}};
      }
    levels.push_back(level);
    seconds.push_back(lv.seconds);
  }
  j["levels"] = levels;
  for (const auto& [cls, fits] : r.orders)
    for (std::size_t o = 0; o < fits.size(); ++o) {
      const auto& f = fits[o];
      json pairwise = json::array();
      for (const double p : f.pairwise) pairwise.push_back(number(p));
      j["orders"][to_string(cls)][r.outputs[o]] = json{{"pairwise", pairwise},
                                                       {"least_squares", number(f.least_squares)},
                                                       {"least_squares_linf", number(f.least_squares_linf)},
                                                       {"first_level", f.first_level},
                                                       {"levels_used", f.n_used},
                                                       {"expected", f.expected},
                                                       {"two_sided", f.two_sided},
                                                       {"within_band", f.within_band},
                                                       {"verdict", f.within_band ? "pass" : f.inconclusive ? "inconclusive" : "fail"},
                                                       {"why", f.why}};
    }
  if (!r.levels.empty()) j["bytes_per_particle"] = j["levels"].back()["bytes_per_particle"];
  j["passed"] = passed;
  j["seconds"] = json{{"levels", seconds}};
  return j.dump(1) + "\n";
}

}  // namespace mfv::verify
