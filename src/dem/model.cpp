#include "dem/model.hpp"

#include <cmath>

namespace dem {

const char* to_string(RollingModel m) {
  switch (m) {
    case RollingModel::None: return "none";
    case RollingModel::Cdt: return "cdt";
    case RollingModel::Epsd: return "epsd";
  }
  return "?";
}

double rayleigh_time(double radius, const Material& m) {
  return M_PI * radius * std::sqrt(m.density / m.shear_modulus) / (0.1631 * m.poisson_ratio + 0.8766);
}

void convert_pair_law(PairLaw& law, const Material& a, const Material& b) {
  const double ea = a.youngs_modulus(), eb = b.youngs_modulus(), na = a.poisson_ratio, nb = b.poisson_ratio;
  law.e_star = 1.0 / ((1 - na * na) / ea + (1 - nb * nb) / eb);
  law.g_star = 1.0 / (2 * (2 - na) * (1 + na) / ea + 2 * (2 - nb) * (1 + nb) / eb);
  const double le = std::log(law.restitution);
  law.beta = le / std::sqrt(le * le + M_PI * M_PI);
  law.tangential_damping_ratio = std::sqrt(4 * law.g_star / law.e_star);
}

}  // namespace dem
