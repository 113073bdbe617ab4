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
  // the lane form: no rolling resistance is a zero rolling friction
  constexpr double k_damp = 1.8257418583505538;  // 2 sqrt(5/6)
  const bool rolling = law.rolling_model != RollingModel::None && law.rolling_friction > 0;
  law.lane.e_star = law.e_star;
  law.lane.g_star = law.g_star;
  law.lane.damping = -k_damp * law.beta;
  law.lane.tangential_damping_ratio = law.tangential_damping_ratio;
  law.lane.sliding_friction = law.sliding_friction;
  law.lane.rolling_friction = rolling ? law.rolling_friction : 0.0;
  law.lane.rolling_damping = law.rolling_damping;
  law.lane.epsd = rolling && law.rolling_model == RollingModel::Epsd ? 1.0 : 0.0;
}

}  // namespace dem
