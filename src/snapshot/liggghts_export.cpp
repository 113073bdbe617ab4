#include "snapshot/liggghts_export.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"
#include "geometry/mesh.hpp"
#include "snapshot/from_state.hpp"
#include "snapshot/liggghts_map.hpp"

namespace snapshot {

namespace {

using dem::Vec3;

// Numbers as LIGGGHTS reads them back exactly: the shortest text that round-trips.
std::string num(double v) {
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

// LIGGGHTS wants every random seed prime and above 10000.
long next_prime(long n) {
  auto prime = [](long k) {
    if (k < 2) return false;
    for (long d = 2; d * d <= k; ++d)
      if (k % d == 0) return false;
    return true;
  };
  while (!prime(n)) ++n;
  return n;
}

class Seeds {
 public:
  explicit Seeds(unsigned long seed) : next_(10007 + long(seed % 100000) * 10007) {}
  long operator()() {
    next_ = next_prime(next_ + 1);
    const long s = next_;
    next_ += 7919;
    return s;
  }

 private:
  long next_;
};

// The axis (0, 1, 2) a unit vector lies along, or -1.
int axis_of(const Vec3& n) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(n[k]) - 1.0) < 1e-12) return k;
  return -1;
}

long steps_for(double seconds, double dt) { return std::max(1L, std::lround(seconds / dt)); }

// A name from the scenario in a deck comment: on one line, and with no '&' (LIGGGHTS joins the
// line after a trailing '&' to this one, which would swallow the next command into the comment).
std::string comment_text(const std::string& name) {
  std::string s = core::one_line(name);
  for (auto& c : s)
    if (c == '&') c = '+';
  return s;
}

struct Refusal {
  const std::string& scenario;
  [[noreturn]] void operator()(const std::string& why) const {
    throw core::InputError(scenario, "cannot export to LIGGGHTS: " + why);
  }
};

// The per-type-pair matrix of one coefficient, row by row, as property/global wants it.
template <class F>
std::string pair_matrix(const dem::Model& m, F value) {
  const std::size_t n = m.materials.size();
  std::string s = std::to_string(n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) s += " " + num(value(m.law(int(a), int(b))));
  return s;
}

std::string stl_of(const std::vector<std::array<Vec3, 3>>& tris, const std::string& name) {
  geometry::TriangleMesh mesh;
  for (const auto& t : tris) {
    const int base = int(mesh.vertices.size());
    for (const auto& v : t) mesh.vertices.push_back(v);
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  return geometry::to_ascii_stl(mesh, core::one_line(name));
}

}  // namespace

ExportedDeck export_liggghts(const dem::Model& m, const std::string& scenario_name) {
  const Refusal refuse{scenario_name};
  const double dt = m.time_step;
  ExportedDeck out;
  auto note = [&](const std::string& s) { out.notes.push_back(s); };

  // --- what LIGGGHTS can and cannot take
  if (!m.bodies.empty())
    refuse("explicit [[particle]] bodies are not exported (LIGGGHTS places bodies through insertion fixes); use a [[factory]]");
  if (m.factories.empty()) refuse("the scenario has no [[factory]], so the deck would insert nothing");
  std::vector<int> used;  // shapes the factories insert, in shape order
  for (const auto& f : m.factories)
    for (int s : f.shapes)
      if (std::find(used.begin(), used.end(), s) == used.end()) used.push_back(s);
  std::sort(used.begin(), used.end());
  bool any_clump = false, any_sphere = false;
  for (int s : used) (m.shapes[s].radii.size() > 1 ? any_clump : any_sphere) = true;
  if (any_clump && any_sphere)
    refuse("it mixes one-sphere shapes with clumps; LIGGGHTS multisphere templates need two spheres or more and "
           "its multisphere integrator does not move free spheres");
  const bool multisphere = any_clump;

  std::set<dem::RollingModel> rolling;
  for (std::size_t a = 0; a < m.materials.size(); ++a)
    for (std::size_t b = a; b < m.materials.size(); ++b) {
      const auto& law = m.law(int(a), int(b));
      const std::string pair = m.materials[a].name + "-" + m.materials[b].name;
      if (law.restitution < 0.05)
        refuse("restitution " + num(law.restitution) + " of " + pair + " is below 0.05, which LIGGGHTS 3.8's Hertz damping does not accept");
      if (law.rolling_model != dem::RollingModel::None) rolling.insert(law.rolling_model);
    }
  if (rolling.size() > 1) refuse("interactions use both \"cdt\" and \"epsd\" rolling models; a LIGGGHTS pair style has one");
  const dem::RollingModel roll = rolling.empty() ? dem::RollingModel::None : *rolling.begin();
  std::string model_args = "model hertz tangential history";
  if (roll != dem::RollingModel::None) model_args += std::string(" rolling_friction ") + dem::to_string(roll);

  for (const auto& p : m.planes)
    if (axis_of(p.normal) < 0)
      refuse("a plane wall whose normal is not along x, y or z (LIGGGHTS primitive planes are axis-aligned); give it as an STL [[wall]] type = \"mesh\"");

  // --- the type map: atom type = material + 1, template type = position in `used` + 1
  LiggghtsMap map;
  map.segheap_version = SEGHEAP_VERSION;
  map.scenario = scenario_name;
  map.time_step = dt;
  map.multisphere = multisphere;
  // the model's skeleton, keeping only the shapes the factories insert
  Snapshot& skel = map.skeleton;
  skel = skeleton(m);
  std::vector<ShapeInfo> all_shapes = std::move(skel.shapes);
  skel.shapes.clear();
  std::map<int, int> template_of;  // shape index -> template type
  for (int s : used) {
    skel.shapes.push_back(all_shapes[s]);
    template_of[s] = int(skel.shapes.size());
  }

  // --- the deck
  Seeds seed(m.seed);
  std::ostringstream d;
  d << "# LIGGGHTS 3.8 deck exported by segheap " << SEGHEAP_VERSION << " from " << comment_text(scenario_name) << "\n"
    << "# (segheap export liggghts). Same experiment as `segheap simulate` of that scenario.\n"
    << "# Run it in this folder:   mpirun -np RANKS liggghts -in " << kDeckFile << "\n"
    << "# Bring it back:           segheap import liggghts post/final.liggghts --out final.snap\n"
    << "# Types (also in " << kMapFile << ", which import reads):\n";
  for (std::size_t k = 0; k < m.materials.size(); ++k)
    d << "#   atom type " << k + 1 << " = material " << comment_text(m.materials[k].name) << "\n";
  for (int s : used)
    d << "#   " << (multisphere ? "multisphere" : "sphere template") << " type " << template_of[s] << " = shape "
      << comment_text(m.shapes[s].name) << " (" << m.shapes[s].radii.size() << " spheres)\n";
  d << "# Contact model: Hertz-Mindlin with tangential history"
    << (roll == dem::RollingModel::None ? "" : std::string(" and ") + dem::to_string(roll) + " rolling friction")
    << ". Known difference:\n"
    << "# LIGGGHTS caps friction at mu*|total normal force| where segheap uses the elastic normal force\n"
    << "# (ARCHITECTURE.md, contact law): they agree at restitution >= 0.9 and differ slightly below.\n\n";

  d << "variable dt equal " << num(dt) << "\n"
    << "atom_style granular\n"
    << (multisphere ? "atom_modify map array sort 0 0\n" : "atom_modify map array\n")
    << "boundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n"
    << "region domain block " << num(m.domain_min.x()) << " " << num(m.domain_max.x()) << " " << num(m.domain_min.y())
    << " " << num(m.domain_max.y()) << " " << num(m.domain_min.z()) << " " << num(m.domain_max.z()) << " units box\n"
    << "create_box " << m.materials.size() << " domain\n"
    << "neighbor " << num(m.skin) << " bin\nneigh_modify delay 0\n\n";

  d << "# materials (E = 2 G (1 + nu)) and per-pair coefficients\n";
  d << "fix m1 all property/global youngsModulus peratomtype";
  for (const auto& mat : m.materials) d << " " << num(mat.youngs_modulus());
  d << "\nfix m2 all property/global poissonsRatio peratomtype";
  for (const auto& mat : m.materials) d << " " << num(mat.poisson_ratio);
  d << "\nfix m3 all property/global coefficientRestitution peratomtypepair "
    << pair_matrix(m, [](const dem::PairLaw& l) { return l.restitution; })
    << "\nfix m4 all property/global coefficientFriction peratomtypepair "
    << pair_matrix(m, [](const dem::PairLaw& l) { return l.sliding_friction; }) << "\n";
  // a pair without rolling resistance gets coefficient 0: no torque under cdt or epsd
  auto rolling_coeff = [](const dem::PairLaw& l) { return l.rolling_model == dem::RollingModel::None ? 0.0 : l.rolling_friction; };
  if (roll != dem::RollingModel::None)
    d << "fix m5 all property/global coefficientRollingFriction peratomtypepair " << pair_matrix(m, rolling_coeff) << "\n";
  if (roll == dem::RollingModel::Epsd)
    d << "fix m6 all property/global coefficientRollingViscousDamping peratomtypepair "
      << pair_matrix(m, [](const dem::PairLaw& l) { return l.rolling_damping; }) << "\n";
  d << "pair_style gran " << model_args << "\npair_coeff * *\ntimestep ${dt}\n";
  const double g = m.gravity.norm();
  if (g > 0)
    d << "fix gravity all gravity " << num(g) << " vector " << num(m.gravity.x() / g) << " " << num(m.gravity.y() / g) << " "
      << num(m.gravity.z() / g) << "\n";
  d << "\n# walls\n";

  for (std::size_t k = 0; k < m.planes.size(); ++k) {
    const auto& p = m.planes[k];
    const int ax = axis_of(p.normal);
    d << "fix plane" << k + 1 << " all wall/gran " << model_args << " primitive type " << p.material + 1 << " "
      << char('x' + ax) << "plane " << num(p.point[ax]) << "\n";
  }
  std::vector<std::string> mesh_fixes;
  // box faces (rectangles): one STL per material
  std::map<int, std::vector<std::array<Vec3, 3>>> rects_by_material;
  for (const auto& r : m.rects) {
    const Vec3 a = r.centre - r.half_u * r.u - r.half_v * r.v, b = r.centre + r.half_u * r.u - r.half_v * r.v,
               c = r.centre + r.half_u * r.u + r.half_v * r.v, e = r.centre - r.half_u * r.u + r.half_v * r.v;
    rects_by_material[r.material].push_back({a, b, c});
    rects_by_material[r.material].push_back({a, c, e});
  }
  auto add_mesh = [&](const std::string& name, int material, const std::vector<std::array<Vec3, 3>>& tris) {
    const std::string fix = "wall" + std::to_string(mesh_fixes.size() + 1);
    const std::string file = fix + "-" + core::file_safe(name) + ".stl";
    out.files.emplace_back(file, stl_of(tris, name));
    d << "fix " << fix << " all mesh/surface file " << file << " type " << material + 1 << "   # " << comment_text(name) << ", "
      << comment_text(m.materials[material].name) << "\n";
    mesh_fixes.push_back(fix);
  };
  for (const auto& [mat, tris] : rects_by_material) add_mesh("box faces", mat, tris);
  for (std::size_t k = 0; k < m.meshes.size(); ++k) {
    const auto& info = m.meshes[k];
    std::vector<std::array<Vec3, 3>> tris;
    int material = m.mesh_triangles[info.first_triangle].material;
    for (int t = info.first_triangle; t < info.first_triangle + info.n_triangles; ++t) {
      const auto& tri = m.mesh_triangles[t];
      if (tri.material != material) refuse("mesh " + info.name + " has triangles of two materials");
      tris.push_back({tri.a, tri.b, tri.c});
    }
    add_mesh(info.name, material, tris);
  }
  if (!mesh_fixes.empty()) {
    d << "fix walls all wall/gran " << model_args << " mesh n_meshes " << mesh_fixes.size() << " meshes";
    for (const auto& f : mesh_fixes) d << " " << f;
    d << "\n";
  }

  d << "\n# shapes: segheap's union mass and principal inertia (spheres written in the principal frame)\n";
  for (int s : used) {
    const auto& sh = m.shapes[s];
    const auto& mat = m.materials[sh.material];
    const int t = template_of[s];
    if (multisphere) {
      d << "fix tmpl" << t << " all particletemplate/multisphere " << seed() << " atom_type " << sh.material + 1
        << " density constant " << num(mat.density) << " nspheres " << sh.radii.size() << " ntry 1000000 spheres";
      for (std::size_t k = 0; k < sh.radii.size(); ++k)
        d << " " << num(sh.offsets[k].x()) << " " << num(sh.offsets[k].y()) << " " << num(sh.offsets[k].z()) << " "
          << num(sh.radii[k]);
      d << " type " << t << " mass " << num(sh.mass) << " inertia_tensor " << num(sh.inertia.x()) << " 0 0 "
        << num(sh.inertia.y()) << " 0 " << num(sh.inertia.z()) << " use_density   # " << comment_text(sh.name) << "\n";
    } else {
      d << "fix tmpl" << t << " all particletemplate/sphere " << seed() << " atom_type " << sh.material + 1
        << " density constant " << num(mat.density) << " radius constant " << num(sh.radii[0]) << "   # " << comment_text(sh.name) << "\n";
    }
    d << "fix dist" << t << " all particledistribution/discrete " << seed() << " 1 tmpl" << t << " 1.0\n";
  }

  d << "\n# insertion: one fix per factory and shape, with segheap's counts; a factory's rate is\n"
    << "# shared among its shapes by count, so the mix stays the same while it pours\n";
  std::int64_t total_bodies = 0;
  double insertion_ends = 0;  // s
  for (std::size_t fi = 0; fi < m.factories.size(); ++fi) {
    const auto& f = m.factories[fi];
    const auto& r = f.region;
    const std::string region = "factory" + std::to_string(fi + 1);
    if (r.kind == dem::InsertionRegion::Kind::Box) {
      d << "region " << region << " block " << num(r.min.x()) << " " << num(r.max.x()) << " " << num(r.min.y()) << " "
        << num(r.max.y()) << " " << num(r.min.z()) << " " << num(r.max.z()) << " units box\n";
    } else {
      const int ax = axis_of(r.axis);
      if (ax < 0) refuse("factory " + std::to_string(fi + 1) + ": a cylinder region whose axis is not along x, y or z");
      const Vec3 top = r.base + r.axis * r.height;
      const int c1 = ax == 0 ? 1 : 0, c2 = ax == 2 ? 1 : 2;
      d << "region " << region << " cylinder " << char('x' + ax) << " " << num(r.base[c1]) << " " << num(r.base[c2]) << " "
        << num(r.radius) << " " << num(std::min(r.base[ax], top[ax])) << " " << num(std::max(r.base[ax], top[ax]))
        << " units box\n";
    }
    const std::int64_t n = f.total();
    total_bodies += n;
    const long every = f.once ? 1 : steps_for(f.insert_every, dt);
    const long start = std::lround(f.start / dt);
    insertion_ends = std::max(insertion_ends, f.start + (f.once ? 0.0 : double(n) / f.rate) + every * dt);
    for (std::size_t k = 0; k < f.shapes.size(); ++k) {
      if (f.counts[k] == 0) continue;
      // "once": the whole count in the first insertion step (insert/rate/region has no "once")
      const double rate = f.once ? double(f.counts[k]) / dt : f.rate * double(f.counts[k]) / double(n);
      d << "fix insert" << fi + 1 << "_" << k + 1 << " all insert/rate/region seed " << seed() << " distributiontemplate dist"
        << template_of[f.shapes[k]] << " nparticles " << f.counts[k] << " particlerate " << num(rate) << " insert_every "
        << every << (start > 0 ? " start " + std::to_string(start) : "") << " overlapcheck yes all_in yes maxattempt "
        << f.max_attempts << " vel constant " << num(f.velocity.x()) << " " << num(f.velocity.y()) << " "
        << num(f.velocity.z()) << " orientation " << (f.random_orientation ? "random" : "template") << " region " << region
        << " ntry_mc 10000   # " << comment_text(m.shapes[f.shapes[k]].name) << "\n";
    }
    note("factory " + std::to_string(fi + 1) + ": give_up_after has no LIGGGHTS counterpart (it warns and carries on when a region is full)");
  }

  const std::string columns = multisphere ? "id type mol x y z vx vy vz radius" : "id type x y z vx vy vz omegax omegay omegaz radius";
  const std::string format =
      multisphere ? "%d %d %d %.10g %.10g %.10g %.10g %.10g %.10g %.10g" : "%d %d %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g";
  const long n_max = steps_for(m.duration, dt);
  const bool speed_stop = m.settled.enabled && m.settled.max_speed > 0;
  d << "\nfix integrate all " << (multisphere ? "multisphere" : "nve/sphere") << "\n"
    << "fix timestep_check all check/timestep/gran " << steps_for(0.01, dt) << " 0.2 0.2\n"
    // kinetic energy as segheap counts it, translational and rotational; the atoms of
    // multisphere bodies carry none of their body's (ke/atom of them reads 0), so bodies are
    // measured by the multisphere computes
    << (multisphere ? "compute ke_t all ke/multisphere\ncompute ke_r all erotate/multisphere\n"
                    : "compute ke_atom all ke/atom\ncompute ke_t all reduce sum c_ke_atom\ncompute ke_r all erotate/sphere\n")
    // the fastest sphere for the settled stop's max_speed; in the thermo line, so that it is
    // current at the end of every run, where the stop reads it
    << (speed_stop ? "variable speed atom sqrt(vx*vx+vy*vy+vz*vz)\ncompute fastest all reduce max v_speed\n" : "")
    << "thermo_style custom step atoms c_ke_t c_ke_r " << (speed_stop ? "c_fastest " : "") << "cpu\nthermo "
    << steps_for(0.01, dt) << "\n"
    << "thermo_modify lost ignore norm no\n"
    << "shell mkdir post\n";
  if (m.snapshot_every > 0)
    d << "dump snapshots all custom " << steps_for(m.snapshot_every, dt) << " post/dump.*.liggghts " << columns << "\n"
      << "dump_modify snapshots format \"" << format << "\"\n";

  if (speed_stop && multisphere)
    note("stop.settled.max_speed is checked on the clumps' spheres, whose speed includes their body's turning: stricter than "
         "segheap's test of each body's centre");
  if (m.settled.enabled) {
    // segheap stops when kinetic energy per body stays below the threshold for `hold`; here
    // it is checked at the end of each window of `hold` (at least 5 ms) after insertion.
    const long window = std::max(steps_for(m.settled.hold, dt), steps_for(0.005, dt));
    const long first = m.settled.after_insertion ? std::min(n_max, steps_for(insertion_ends, dt)) : window;
    d << "\n# stop: duration " << num(m.duration) << " s, or settled (kinetic energy per body, translational and rotational, below "
      << num(m.settled.kinetic_energy_per_body) << " J"
      << (speed_stop ? ", and no sphere faster than " + num(m.settled.max_speed) + " m/s," : "") << " at the end of a "
      << num(window * dt) << " s window" << (m.settled.after_insertion ? " after insertion" : "") << ")\n"
      << "variable ke_per_body equal (c_ke_t+c_ke_r)/" << total_bodies << "\nvariable now equal step\n";
    if (speed_stop) d << "variable fastest equal c_fastest\n";
    d << "run " << first << "\n"
      << "label settle\n"
      << "if \"${now} >= " << n_max << "\" then \"jump SELF settled\"\n"
      << "run " << window << "\n"
      << "if \"${ke_per_body} < " << num(m.settled.kinetic_energy_per_body)
      << (speed_stop ? " && ${fastest} < " + num(m.settled.max_speed) : "") << "\" then \"jump SELF settled\"\n"
      << "jump SELF settle\n"
      << "label settled\n";
  } else {
    d << "\n# stop: duration " << num(m.duration) << " s\nrun " << n_max << "\n";
  }
  d << "\n# the final state, for segheap import liggghts\n";
  if (m.snapshot_every > 0) d << "undump snapshots\n";
  d << "dump final all custom 1 post/final.liggghts " << columns << "\n"
    << "dump_modify final format \"" << format << "\"\nrun 0\n";

  if (m.checkpoint_every > 0)
    note("checkpoint_every (wall seconds) is not exported: add a LIGGGHTS `restart` command (every N steps) if the run needs one");
  note("max_overlap: LIGGGHTS does not stop on overlaps; its check/timestep/gran reports the time step against Rayleigh and Hertz times");
  if (m.per_sphere_skin())
    note("skin_min: LIGGGHTS has one skin for all atoms; the deck's neighbor skin is the widest (skin = " + num(m.skin) + " m)");
  note("threads: LIGGGHTS runs on the MPI ranks given to mpirun");

  out.files.insert(out.files.begin(), {kDeckFile, d.str()});
  out.files.emplace_back(kMapFile, encode_map(map));
  return out;
}

}  // namespace snapshot
