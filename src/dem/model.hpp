// The compiled, immutable description of a DEM run (cf. MuJoCo's mjModel): everything the
// step needs that never changes while it runs. Built once by scenario::compile().
#pragma once
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/contact_lane.hpp"

namespace dem {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

enum class RollingModel { None, Cdt, Epsd };
const char* to_string(RollingModel m);

struct Material {
  std::string name;
  double density = 0;        // kg/m³
  double shear_modulus = 0;  // Pa
  double poisson_ratio = 0;
  std::array<std::uint8_t, 3> colour{0, 0, 0};  // sRGB, how renders draw it (outputs only)
  bool has_colour = false;                       // false: renders pick from a fixed palette
  double youngs_modulus() const { return 2 * shear_modulus * (1 + poisson_ratio); }
};

// One unordered material pair's interaction, with the Hertz-Mindlin constants
// pre-converted (validation.md): the contact loop does no material look-ups.
struct PairLaw {
  double restitution = 0, sliding_friction = 0, rolling_friction = 0;
  RollingModel rolling_model = RollingModel::None;
  double rolling_damping = 0.3;  // epsd viscous damping ratio
  double e_star = 0;             // 1/E* = (1-ν_i²)/E_i + (1-ν_j²)/E_j
  double g_star = 0;             // 1/G* = 2(2-ν_i)(1+ν_i)/E_i + 2(2-ν_j)(1+ν_j)/E_j
  double beta = 0;               // ln e / sqrt(ln² e + π²)
  double tangential_damping_ratio = 0;  // sqrt(S_t / S_n) = sqrt(4 G* / E*)
  LaneLaw lane;                  // all of the above as the force law reads it (contact_lane.hpp)
};

// A rigid body shape: spheres in the principal frame (centre of mass at the origin).
struct Shape {
  std::string name;
  int material = 0;
  std::vector<Vec3> offsets;  // (n_spheres) template-frame sphere centres, m
  std::vector<double> radii;  // (n_spheres) m
  double volume = 0;          // of the union of the spheres
  double mass = 0;
  Vec3 inertia;               // principal moments, kg m²
  double inv_mass = 0;        // 1 / mass and 1 / inertia, for the step's multiplications
  Vec3 inv_inertia = Vec3::Zero();
  double bounding_radius = 0; // from the centre of mass to the farthest sphere surface
  bool isotropic = false;     // equal principal moments (a sphere): rotation needs no splitting
  bool ball = false;          // one sphere at the centre of mass: the drift's fast path, no lever arms
  Quat written_frame = Quat::Identity();  // principal frame -> the frame the spheres were written in
  Vec3 written_com = Vec3::Zero();        // centre of mass in the written frame
};

struct PlaneWall {           // infinite; bodies live on the side `normal` points to
  Vec3 point, normal;
  int material = 0;
};

struct RectWall {            // a finite rectangle (a box face): contact with its closest point
  Vec3 centre, u, v;         // u, v: unit in-plane axes
  double half_u = 0, half_v = 0;
  Vec3 normal;               // u × v
  int material = 0;
};

// Whether some law keeps a rolling spring (epsd), so that contacts need its history column.
inline bool keeps_rolling_history(const std::vector<PairLaw>& laws) {
  return std::any_of(laws.begin(), laws.end(), [](const PairLaw& l) { return l.lane.epsd != 0; });
}

// Distance from p to a rectangle wall and the unit vector from its closest point to p
// (the wall's normal, or its reverse, where p projects inside the rectangle; the normal
// itself if p lies on it).
struct RectGap {
  double distance;
  Vec3 direction;
};
inline RectGap gap_to(const RectWall& w, const Vec3& p) {
  const Vec3 d = p - w.centre;
  const double a = d.dot(w.u), b = d.dot(w.v), n = d.dot(w.normal);
  // over the face: the distance along the normal, no square root
  if (std::abs(a) <= w.half_u && std::abs(b) <= w.half_v) return {std::abs(n), n < 0 ? Vec3(-w.normal) : w.normal};
  // beyond an edge or a corner: to the closest point of the rim
  const Vec3 off = d - std::clamp(a, -w.half_u, w.half_u) * w.u - std::clamp(b, -w.half_v, w.half_v) * w.v;
  const double dist = off.norm();
  return {dist, dist > 0 ? Vec3(off / dist) : w.normal};
}

// One triangle of a mesh wall (all meshes' triangles in one array). Vertex and facet ids
// are global, so contacts can be filtered by adjacency (see mesh_contacts.hpp).
struct MeshTriangle {
  Vec3 a, b, c, normal;
  std::array<int, 3> vertex{};  // global vertex ids of a, b, c
  int facet = 0;                // coplanar connected triangles share a facet (contact history key)
  int material = 0;
  int mesh = 0;
};

struct MeshInfo {
  std::string name;
  int first_triangle = 0, n_triangles = 0;
};

// A region bodies are inserted into (whole bodies, bounding sphere inside).
struct InsertionRegion {
  enum class Kind { Box, Cylinder } kind = Kind::Box;
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();   // box
  Vec3 base = Vec3::Zero(), axis{0, 0, 1};       // cylinder: base centre, unit axis
  double radius = 0, height = 0;
  // axis-aligned bounding box of the region
  void bounds(Vec3& lo, Vec3& hi) const {
    if (kind == Kind::Box) {
      lo = min, hi = max;
      return;
    }
    const Vec3 top = base + axis * height;
    lo = base.cwiseMin(top) - Vec3::Constant(radius);
    hi = base.cwiseMax(top) + Vec3::Constant(radius);
  }
};

struct Factory {
  InsertionRegion region;
  std::vector<int> shapes;             // (n_mix) shape index
  std::vector<std::int64_t> counts;    // (n_mix) bodies of each shape to insert
  bool once = false;                   // all at `start`, else at `rate`
  double rate = 0;                     // bodies per second
  double start = 0;                    // s
  double insert_every = 1e-3;          // s between insertion rounds (rate factories)
  Vec3 velocity = Vec3::Zero();
  bool random_orientation = true;
  int max_attempts = 500;              // random positions tried per body and round
  double give_up_after = 1.0;          // s simulated without a placement while bodies are due
  std::int64_t total() const {
    std::int64_t n = 0;
    for (auto c : counts) n += c;
    return n;
  }
};

// [stop] settled: after insertion, kinetic energy per body below a threshold for a while.
struct SettledStop {
  bool enabled = false;
  double kinetic_energy_per_body = 1e-9;  // J
  double hold = 0.01;                     // s it must stay below
  bool after_insertion = true;
  // and, when set (> 0), every live body's centre moving slower than this (m/s): a mean
  // energy alone lets a stream's last bodies be still falling when the bed is quiet
  double max_speed = 0;
};

struct InitialBody {
  int shape = 0;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), angular_velocity = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

struct Model {
  std::string source;                 // scenario file
  std::vector<Material> materials;
  std::vector<PairLaw> pair_laws;     // (n_materials x n_materials), symmetric
  std::vector<Shape> shapes;
  std::vector<PlaneWall> planes;
  std::vector<RectWall> rects;
  std::vector<MeshTriangle> mesh_triangles;
  std::vector<MeshInfo> meshes;
  int n_mesh_vertices = 0, n_mesh_facets = 0;
  std::vector<InitialBody> bodies;
  std::vector<Factory> factories;
  SettledStop settled;
  Vec3 gravity{0, 0, -9.81};
  Vec3 domain_min, domain_max;
  // The first [[wall]] of type "box": the container renders and layer bins are framed by.
  bool has_container = false;
  Vec3 container_min = Vec3::Zero(), container_max = Vec3::Zero();
  double time_step = 0, rayleigh_time = 0, duration = 0;
  bool time_step_auto = true;
  double rayleigh_fraction = 0.2;
  double skin = 0;                    // neighbour-list skin, m (each sphere's largest, with skin_min)
  // Per-sphere skins (skin_min < skin): at each build a sphere's skin is what it covers in
  // skin_steps steps at its speed then, twice over, between skin_min and skin; a bed at rest
  // lists only its near partners while a falling stream keeps the widest skin. skin_min ==
  // skin: one skin for all (the list and every result as with a single skin).
  double skin_min = 0;
  int skin_steps = 0;
  bool per_sphere_skin() const { return skin_min < skin; }
  double max_overlap = 0.05;          // overlap / radius beyond which the run is stopped as unstable
  unsigned long seed = 1;
  int threads = 0;
  std::string output_directory = "out/run";
  double snapshot_every = 0;          // s simulated (0 = final only)
  double checkpoint_every = 0;        // s wall clock (0 = none)
  std::vector<std::string> warnings;  // found while compiling (a time step near the limit, ...)

  const PairLaw& law(int mat_a, int mat_b) const { return pair_laws[mat_a * materials.size() + mat_b]; }
};

// Rayleigh time of a sphere: π R sqrt(ρ/G) / (0.1631 ν + 0.8766).
double rayleigh_time(double radius, const Material& m);
// Fills e_star, g_star, beta, the damping ratio and the lane form of a law from its two
// materials (the law's own restitution, friction and rolling model set first).
void convert_pair_law(PairLaw& law, const Material& a, const Material& b);

}  // namespace dem
