#include "mfv/particles/particle_set.hpp"

#include "mfv/core/error.hpp"

#include <limits>

namespace mfv {

template <int Dim, typename Scalar>
void ParticleSet<Dim, Scalar>::add(const Vec<Dim, Scalar>& x, Scalar volume, int side) {
  positions.push_back(x);
  volumes.push_back(volume);
  sides.push_back(side);
  if (!h.empty()) h.push_back(std::numeric_limits<Scalar>::quiet_NaN());
  if (!wall.empty()) wall.push_back(0);
  for (auto& column : fields) column.push_back(Scalar(0));
}

template <int Dim, typename Scalar>
std::vector<Index> ParticleSet<Dim, Scalar>::fluid_indices() const {
  std::vector<Index> out;
  out.reserve(size());
  for (std::size_t j = 0; j < size(); ++j)
    if (!is_wall(j)) out.push_back(static_cast<Index>(j));
  return out;
}

template <int Dim, typename Scalar>
std::optional<std::size_t> ParticleSet<Dim, Scalar>::find_field(const std::string& name) const {
  for (std::size_t c = 0; c < field_names.size(); ++c)
    if (field_names[c] == name) return c;
  return std::nullopt;
}

template <int Dim, typename Scalar>
const std::vector<Scalar>& ParticleSet<Dim, Scalar>::field(const std::string& name) const {
  if (const auto c = find_field(name)) return fields[*c];
  std::string known;
  for (const auto& n : field_names) known += (known.empty() ? "" : ", ") + n;
  throw InputError("no field column '" + name + "' (fields present: " +
                   (known.empty() ? std::string("none") : known) + ")");
}

template <int Dim, typename Scalar>
std::vector<Scalar>& ParticleSet<Dim, Scalar>::set_field(const std::string& name) {
  if (const auto c = find_field(name)) return fields[*c];
  field_names.push_back(name);
  fields.emplace_back(size(), Scalar(0));
  return fields.back();
}

template <int Dim>
std::vector<std::string> prior_gradient_columns(const std::string& name) {
  const char* axes[3] = {"_x", "_y", "_z"};
  std::vector<std::string> out;
  for (int a = 0; a < Dim; ++a) out.push_back(name + axes[a]);
  return out;
}

template struct ParticleSet<1, double>;
template struct ParticleSet<2, double>;
template struct ParticleSet<3, double>;
template struct ParticleSet<1, long double>;
template struct ParticleSet<2, long double>;
template struct ParticleSet<3, long double>;
template std::vector<std::string> prior_gradient_columns<1>(const std::string&);
template std::vector<std::string> prior_gradient_columns<2>(const std::string&);
template std::vector<std::string> prior_gradient_columns<3>(const std::string&);

}  // namespace mfv
