// Small DEM cases for the validation tests, written as scenario TOML so the loader and the
// compiler are exercised too.
#pragma once
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "dem/model.hpp"
#include "dem/simulation.hpp"
#include "dem/state.hpp"
#include "dem/step.hpp"
#include "scenario/scenario.hpp"

namespace dem_cases {

inline std::string num(double v) {
  if (std::isinf(v)) return "inf";
  std::ostringstream o;
  o.precision(17);
  o << v;
  std::string s = o.str();
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}
inline std::string vec(double x, double y, double z) { return "[" + num(x) + ", " + num(y) + ", " + num(z) + "]"; }

inline std::string simulation(double dt, double gx = 0, double gy = 0, double gz = 0, double extent = 1.0) {
  return "[simulation]\nduration = 1.0\ntime_step = " + num(dt) + "\ngravity = " + vec(gx, gy, gz) +
         "\ndomain = { min = " + vec(-extent, -extent, -extent) + ", max = " + vec(extent, extent, extent) + " }\n";
}
inline std::string material(const std::string& name, double density, double youngs, double poisson) {
  const double g = std::isinf(youngs) ? youngs : youngs / (2 * (1 + poisson));
  return "[[material]]\nname = \"" + name + "\"\ndensity = " + num(density) + "\nshear_modulus = " + num(g) +
         "\npoisson_ratio = " + num(poisson) + "\n";
}
inline std::string interaction(const std::string& a, const std::string& b, double e, double mu, double mu_r = 0,
                               const std::string& model = "none") {
  return "[[interaction]]\nmaterials = [\"" + a + "\", \"" + b + "\"]\nrestitution = " + num(e) +
         "\nsliding_friction = " + num(mu) + "\nrolling_friction = " + num(mu_r) + "\nrolling_model = \"" + model + "\"\n";
}
inline std::string sphere_shape(const std::string& name, const std::string& mat, double r) {
  return "[[shape]]\nname = \"" + name + "\"\nmaterial = \"" + mat + "\"\nspheres = [[0.0, 0.0, 0.0, " + num(r) + "]]\n";
}
inline std::string plane(double nx, double ny, double nz, const std::string& mat, double px = 0, double py = 0, double pz = 0) {
  return "[[wall]]\ntype = \"plane\"\npoint = " + vec(px, py, pz) + "\nnormal = " + vec(nx, ny, nz) + "\nmaterial = \"" + mat +
         "\"\n";
}
inline std::string particle(const std::string& shape, double x, double y, double z, double vx = 0, double vy = 0,
                            double vz = 0, double wx = 0, double wy = 0, double wz = 0) {
  return "[[particle]]\nshape = \"" + shape + "\"\nposition = " + vec(x, y, z) + "\nvelocity = " + vec(vx, vy, vz) +
         "\nangular_velocity = " + vec(wx, wy, wz) + "\n";
}

// A jittered lattice of two sizes (radii 0.5 and 0.35 mm) falling at 0.2 m/s into a
// 20 x 6 mm box, nx x 3 x nz spheres (10 x 40: ~1200, enough to run every loop on several
// threads); `simulation_keys` go into [simulation], `shapes` after the two balls' shapes.
inline std::string falling_pile(int nx, int nz, const std::string& simulation_keys = "", const std::string& shapes = "") {
  std::string sim = simulation(2e-6, 0, 0, -9.81, 0.1);
  sim.insert(sim.find("duration"), simulation_keys);
  std::string t = sim + material("A", 1000, 10e6, 0.25) + material("W", 1190, 100e6, 0.25) +
                  interaction("A", "A", 0.3, 0.5, 0.05, "cdt") + interaction("A", "W", 0.3, 0.4, 0.05, "cdt") +
                  sphere_shape("big", "A", 5e-4) + sphere_shape("small", "A", 3.5e-4) + shapes +
                  "[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.02, 0.006, 0.06]\nopen = [\"z+\"]\nmaterial = \"W\"\n";
  int k = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < nx; ++ix, ++k)
        t += particle(k % 3 ? "big" : "small", 0.001 + 0.0019 * ix + 1e-5 * (k % 7), 0.001 + 0.0019 * iy,
                      0.002 + 0.0013 * iz, 0, 0, -0.2);
  return t;
}

// falling_pile's box with a lattice of clumps instead, nx x 2 x nz, tumbling as they fall:
// a rod of three spheres and a lump of four, of unequal radii (0.25-0.4 mm).
inline std::string falling_clumps(int nx, int nz, const std::string& simulation_keys = "") {
  std::string t = falling_pile(0, 0, simulation_keys,
                               "[[shape]]\nname = \"rod\"\nmaterial = \"A\"\nspheres = [[-4e-4, 0.0, 0.0, 2.5e-4], "
                               "[0.0, 0.0, 0.0, 4e-4], [4e-4, 0.0, 0.0, 3e-4]]\n"
                               "[[shape]]\nname = \"lump\"\nmaterial = \"A\"\nspheres = [[0.0, 0.0, 0.0, 3.5e-4], "
                               "[3e-4, 0.0, 0.0, 2.5e-4], [0.0, 3e-4, 0.0, 3e-4], [0.0, 0.0, 3e-4, 2.5e-4]]\n");
  int k = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < 2; ++iy)
      for (int ix = 0; ix < nx; ++ix, ++k)
        t += particle(k % 2 ? "rod" : "lump", 0.0015 + 0.0023 * ix + 1e-5 * (k % 7), 0.0015 + 0.003 * iy, 0.002 + 0.002 * iz,
                      0, 0, -0.2, 40.0 * (k % 5 - 2), 30.0 * (k % 3 - 1), 50.0 * (k % 4 - 1.5));
  return t;
}

using SpherePairs = std::set<std::pair<std::int32_t, std::int32_t>>;

// The pairs (i < j) the neighbour list holds; a pair listed twice or out of order is a
// failure of the list, reported by `fail`.
template <class Fail>
SpherePairs listed_pairs(const dem::State& s, Fail&& fail) {
  SpherePairs listed;
  const auto& nl = s.neighbours;
  for (std::size_t i = 0; i < s.n_spheres(); ++i)
    for (std::int32_t p = nl.start[i]; p < nl.start[i + 1]; ++p)
      if (std::int32_t(i) >= nl.partner[p] || !listed.insert({std::int32_t(i), nl.partner[p]}).second) fail(std::int32_t(i), nl.partner[p]);
  return listed;
}

// Every pair of live spheres of different bodies closer than r_i + r_j + pad(i, j), by brute force.
template <class Pad>
SpherePairs pairs_within(const dem::State& s, Pad&& pad) {
  SpherePairs found;
  for (std::size_t i = 0; i < s.n_spheres(); ++i)
    for (std::size_t j = i + 1; j < s.n_spheres(); ++j) {
      if (s.sphere_body[i] == s.sphere_body[j] || !s.alive[s.sphere_body[i]] || !s.alive[s.sphere_body[j]]) continue;
      const double reach = s.sphere_radius[i] + s.sphere_radius[j] + pad(i, j);
      if ((s.sphere_position[j] - s.sphere_position[i]).squaredNorm() < reach * reach) found.insert({std::int32_t(i), std::int32_t(j)});
    }
  return found;
}

inline dem::Model compile(const std::string& text) { return scenario::compile_scenario_text(text, "test.toml"); }

// What stops a run of `duration` s from the model's initial state: the RunError's message,
// or "" when it runs to the end.
inline std::string run_error(const dem::Model& m, double duration) {
  dem::State s = dem::initial_state(m);
  dem::RunOptions o;
  o.duration = duration;
  try {
    dem::run(m, s, o);
  } catch (const core::RunError& e) {
    return e.what();
  }
  return "";
}

}  // namespace dem_cases
