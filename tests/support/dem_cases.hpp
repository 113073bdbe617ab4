// Small DEM cases for the validation tests, written as scenario TOML so the loader and the
// compiler are exercised too.
#pragma once
#include <cmath>
#include <sstream>
#include <string>

#include "dem/model.hpp"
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

inline dem::Model compile(const std::string& text) { return scenario::compile_scenario_text(text, "test.toml"); }

}  // namespace dem_cases
