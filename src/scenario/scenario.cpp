#include "scenario/scenario.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/assets.hpp"
#include "geometry/clump_mass.hpp"
#include "geometry/mesh.hpp"
#include "scenario/shape_file.hpp"
#include "scenario/toml_reader.hpp"

namespace scenario {
namespace {

using dem::Vec3;

Vec3 vec3(TableReader& r, const std::string& key, std::optional<Vec3> fallback = std::nullopt) {
  if (!r.has(key)) {
    if (fallback) return *fallback;
    r.numbers(key, 3);  // throws "missing"
  }
  const auto v = r.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

// Every [[name]] entry as a table; a non-table entry is an error.
std::vector<const toml::table*> tables(const toml::table& root, const std::string& key, const std::string& file) {
  std::vector<const toml::table*> out;
  const toml::node* n = root.get(key);
  if (!n) return out;
  if (!n->is_array_of_tables())
    throw core::InputError(file + ":" + std::to_string(n->source().begin.line) + ": " + key,
                           "expected [[" + key + "]] tables");
  for (const auto& e : *n->as_array()) out.push_back(e.as_table());
  return out;
}

const toml::table* table(const toml::table& root, const std::string& key, const std::string& file) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  if (!n->is_table())
    throw core::InputError(file + ":" + std::to_string(n->source().begin.line) + ": " + key, "expected a [" + key + "] table");
  return n->as_table();
}

int material_index(const std::map<std::string, int>& m, const std::string& name, const std::string& where) {
  auto it = m.find(name);
  if (it == m.end()) throw core::InputError(where, "unknown material '" + name + "'");
  return it->second;
}

std::filesystem::path resolve(const std::string& rel, const std::filesystem::path& base) {
  const std::filesystem::path p(rel);
  if (p.is_absolute() || std::filesystem::exists(base / p)) return base / p;
  // paths like "assets/clumps/taed-5.toml" or "clumps/taed-5.toml" from the shipped assets
  const auto assets = core::assets_dir();
  if (std::filesystem::exists(assets.parent_path() / p)) return assets.parent_path() / p;
  if (std::filesystem::exists(assets / p)) return assets / p;
  return base / p;
}

// Appends a mesh's triangles to the model (global vertex and facet ids).
void add_mesh(dem::Model& m, const geometry::TriangleMesh& mesh, int material, const std::string& name) {
  dem::MeshInfo info;
  info.name = name;
  info.first_triangle = int(m.mesh_triangles.size());
  info.n_triangles = int(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    dem::MeshTriangle mt;
    mt.a = mesh.vertices[tri[0]];
    mt.b = mesh.vertices[tri[1]];
    mt.c = mesh.vertices[tri[2]];
    mt.normal = mesh.normals[t];
    for (int k = 0; k < 3; ++k) mt.vertex[k] = tri[k] + m.n_mesh_vertices;
    mt.facet = mesh.facet[t] + m.n_mesh_facets;
    mt.material = material;
    mt.mesh = int(m.meshes.size());
    m.mesh_triangles.push_back(mt);
  }
  m.n_mesh_vertices += int(mesh.vertices.size());
  m.n_mesh_facets += mesh.n_facets;
  m.meshes.push_back(info);
}

dem::Model compile(const toml::table& root, const std::string& file, const std::filesystem::path& base) {
  dem::Model m;
  m.source = file;
  {
    TableReader top(root, file, "");
    for (const char* k : {"simulation", "material", "interaction", "shape", "wall", "particle", "output"}) top.node(k);
    if (root.contains("factory"))
      throw core::InputError(top.where("factory"), "factories are not supported by this version of segheap yet");
    if (root.contains("stop"))
      throw core::InputError(top.where("stop"), "stop criteria are not supported by this version yet; use simulation.duration");
    top.reject_unknown();
  }

  // [simulation]
  const toml::table* sim = table(root, "simulation", file);
  if (!sim) throw core::InputError(file, "missing [simulation] table");
  TableReader s(*sim, file, "simulation.");
  m.duration = s.number("duration");
  if (!(m.duration > 0)) throw core::InputError(s.where("duration"), "must be > 0");
  bool dt_auto = true;
  double dt_user = 0;
  if (const toml::node* n = s.node("time_step")) {
    if (auto t = n->value<std::string>()) {
      if (*t != "auto") throw core::InputError(s.where("time_step"), "expected \"auto\" or seconds");
    } else if (auto v = n->value<double>()) {
      dt_auto = false;
      dt_user = *v;
      if (!(dt_user > 0)) throw core::InputError(s.where("time_step"), "must be > 0");
    } else {
      throw core::InputError(s.where("time_step"), "expected \"auto\" or seconds");
    }
  }
  m.rayleigh_fraction = s.number("rayleigh_fraction", 0.2);
  if (!(m.rayleigh_fraction > 0 && m.rayleigh_fraction <= 1)) throw core::InputError(s.where("rayleigh_fraction"), "must be in (0, 1]");
  m.gravity = vec3(s, "gravity", Vec3(0, 0, -9.81));
  const double seed = s.number("seed", 1);
  if (seed < 0 || seed != std::floor(seed)) throw core::InputError(s.where("seed"), "must be a whole number >= 0");
  m.seed = static_cast<unsigned long>(seed);
  const double threads = s.number("threads", 0);
  if (threads < 0 || threads != std::floor(threads)) throw core::InputError(s.where("threads"), "must be a whole number >= 0");
  m.threads = int(threads);
  const toml::node* dom = s.node("domain");
  if (!dom || !dom->is_table()) throw core::InputError(s.where("domain"), "missing { min = [x, y, z], max = [x, y, z] }");
  {
    TableReader d(*dom->as_table(), file, "simulation.domain.");
    m.domain_min = vec3(d, "min");
    m.domain_max = vec3(d, "max");
    d.reject_unknown();
    if (!((m.domain_max - m.domain_min).array() > 0).all()) throw core::InputError(s.where("domain"), "max must exceed min on every axis");
  }
  const bool skin_given = s.has("skin");
  if (skin_given) {
    m.skin = s.number("skin");
    if (!(m.skin > 0)) throw core::InputError(s.where("skin"), "must be > 0");
  }
  s.reject_unknown();

  // [[material]]
  std::map<std::string, int> materials;
  std::size_t idx = 0;
  for (const auto* t : tables(root, "material", file)) {
    TableReader r(*t, file, "material[" + std::to_string(idx++) + "].");
    dem::Material mat;
    mat.name = r.text("name");
    mat.density = r.number("density");
    mat.shear_modulus = r.number("shear_modulus");
    mat.poisson_ratio = r.number("poisson_ratio");
    r.reject_unknown();
    if (!(mat.density > 0)) throw core::InputError(r.where("density"), "must be > 0");
    if (!(mat.shear_modulus > 0)) throw core::InputError(r.where("shear_modulus"), "must be > 0 (inf for a rigid wall)");
    if (!(mat.poisson_ratio > -1 && mat.poisson_ratio < 0.5)) throw core::InputError(r.where("poisson_ratio"), "must be in (-1, 0.5)");
    if (materials.count(mat.name)) throw core::InputError(r.where("name"), "material '" + mat.name + "' defined twice");
    materials[mat.name] = int(m.materials.size());
    m.materials.push_back(mat);
  }
  if (m.materials.empty()) throw core::InputError(file, "needs at least one [[material]]");
  const std::size_t nm = m.materials.size();

  // [[interaction]]
  m.pair_laws.assign(nm * nm, dem::PairLaw{});
  std::vector<char> have(nm * nm, 0);
  idx = 0;
  for (const auto* t : tables(root, "interaction", file)) {
    TableReader r(*t, file, "interaction[" + std::to_string(idx++) + "].");
    const toml::node* names = r.node("materials");
    const auto* arr = names ? names->as_array() : nullptr;
    if (!arr || arr->size() != 2 || !(*arr)[0].is_string() || !(*arr)[1].is_string())
      throw core::InputError(r.where("materials"), "expected [\"A\", \"B\"]");
    const int a = material_index(materials, *(*arr)[0].value<std::string>(), r.where("materials"));
    const int b = material_index(materials, *(*arr)[1].value<std::string>(), r.where("materials"));
    dem::PairLaw law;
    law.restitution = r.number("restitution");
    law.sliding_friction = r.number("sliding_friction");
    law.rolling_friction = r.number("rolling_friction", 0.0);
    const std::string model = r.text("rolling_model", "none");
    law.rolling_damping = r.number("rolling_damping", 0.3);
    r.reject_unknown();
    if (!(law.restitution > 0 && law.restitution <= 1)) throw core::InputError(r.where("restitution"), "must be in (0, 1]");
    if (!(law.sliding_friction >= 0)) throw core::InputError(r.where("sliding_friction"), "must be >= 0");
    if (!(law.rolling_friction >= 0)) throw core::InputError(r.where("rolling_friction"), "must be >= 0");
    if (!(law.rolling_damping >= 0)) throw core::InputError(r.where("rolling_damping"), "must be >= 0");
    if (model == "none") law.rolling_model = dem::RollingModel::None;
    else if (model == "cdt") law.rolling_model = dem::RollingModel::Cdt;
    else if (model == "epsd") law.rolling_model = dem::RollingModel::Epsd;
    else throw core::InputError(r.where("rolling_model"), "expected \"none\", \"cdt\" or \"epsd\", got \"" + model + "\"");
    if (have[a * nm + b]) throw core::InputError(r.where("materials"), "pair given twice");
    dem::convert_pair_law(law, m.materials[a], m.materials[b]);
    m.pair_laws[a * nm + b] = m.pair_laws[b * nm + a] = law;
    have[a * nm + b] = have[b * nm + a] = 1;
  }

  // [[shape]]
  std::map<std::string, int> shapes;
  idx = 0;
  for (const auto* t : tables(root, "shape", file)) {
    TableReader r(*t, file, "shape[" + std::to_string(idx++) + "].");
    dem::Shape shape;
    shape.name = r.text("name");
    std::string material = r.text("material", "");
    std::vector<geometry::Sphere> spheres;
    if (r.has("file")) {
      if (r.has("spheres")) throw core::InputError(r.where("file"), "give spheres or file, not both");
      const ShapeFile sf = load_shape_file(resolve(r.text("file"), base));
      spheres = sf.spheres;
      if (material.empty()) material = sf.material;
    } else {
      spheres = r.spheres("spheres");
    }
    if (material.empty()) throw core::InputError(r.where("material"), "missing (the shape's material)");
    shape.material = material_index(materials, material, r.where("material"));
    r.reject_unknown();
    if (shapes.count(shape.name)) throw core::InputError(r.where("name"), "shape '" + shape.name + "' defined twice");
    const auto props = geometry::union_mass_properties(spheres);
    const auto principal = geometry::to_principal_frame(spheres, props);
    const double rho = m.materials[shape.material].density;
    shape.volume = props.volume;
    shape.mass = props.volume * rho;
    shape.inertia = props.principal_inertia * rho;
    for (const auto& sp : principal) {
      shape.offsets.push_back(sp.centre);
      shape.radii.push_back(sp.radius);
      shape.bounding_radius = std::max(shape.bounding_radius, sp.centre.norm() + sp.radius);
    }
    shape.written_frame = dem::Quat(props.axes);
    shape.written_com = props.centre_of_mass;
    shapes[shape.name] = int(m.shapes.size());
    m.shapes.push_back(shape);
  }

  // [[wall]]
  std::set<int> wall_materials;
  idx = 0;
  for (const auto* t : tables(root, "wall", file)) {
    TableReader r(*t, file, "wall[" + std::to_string(idx++) + "].");
    const std::string type = r.text("type");
    const int mat = material_index(materials, r.text("material"), r.where("material"));
    wall_materials.insert(mat);
    if (type == "plane") {
      dem::PlaneWall w;
      w.point = vec3(r, "point");
      w.normal = vec3(r, "normal");
      if (!(w.normal.norm() > 0)) throw core::InputError(r.where("normal"), "must not be zero");
      w.normal.normalize();
      w.material = mat;
      m.planes.push_back(w);
    } else if (type == "box") {
      const Vec3 lo = vec3(r, "min"), hi = vec3(r, "max");
      if (!((hi - lo).array() > 0).all()) throw core::InputError(r.where("max"), "must exceed min on every axis");
      std::set<std::string> open;
      if (const toml::node* o = r.node("open")) {
        const auto* a = o->as_array();
        if (!a) throw core::InputError(r.where("open"), "expected a list like [\"z+\"]");
        for (const auto& e : *a) {
          auto f = e.value<std::string>();
          static const std::set<std::string> faces = {"x-", "x+", "y-", "y+", "z-", "z+"};
          if (!f || !faces.count(*f)) throw core::InputError(r.where("open"), "faces are x-, x+, y-, y+, z-, z+");
          open.insert(*f);
        }
      }
      bool as_mesh = false;
      if (const toml::node* mn = r.node("mesh")) {
        if (!mn->is_boolean()) throw core::InputError(r.where("mesh"), "expected true or false");
        as_mesh = *mn->value<bool>();
      }
      if (as_mesh) {
        add_mesh(m, geometry::box_mesh(lo, hi, open), mat, "box " + std::to_string(idx - 1));
      } else {
        const Vec3 c = (lo + hi) / 2, h = (hi - lo) / 2;
        // each closed face a rectangle; its normal points into the box
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            const std::string face = std::string(1, char('x' + axis)) + (side ? "+" : "-");
            if (open.count(face)) continue;
            dem::RectWall w;
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            w.centre = c;
            w.centre[axis] = side ? hi[axis] : lo[axis];
            w.u = Vec3::Unit(a1);
            w.v = Vec3::Unit(a2);
            w.half_u = h[a1];
            w.half_v = h[a2];
            w.normal = Vec3::Unit(axis) * (side ? -1.0 : 1.0);
            w.material = mat;
            m.rects.push_back(w);
          }
      }
    } else if (type == "mesh") {
      const std::string stl = r.text("file");
      const double scale = r.number("scale", 1.0);
      if (!(scale > 0)) throw core::InputError(r.where("scale"), "must be > 0");
      auto mesh = geometry::load_stl(resolve(stl, base), scale);
      if (r.has("translate")) mesh.translate(vec3(r, "translate"));
      add_mesh(m, mesh, mat, stl);
    } else if (type == "funnel") {
      geometry::FunnelSpec f;
      f.top_diameter = r.number("top_diameter");
      f.outlet_diameter = r.number("outlet_diameter");
      f.height = r.number("height");
      f.outlet_centre = vec3(r, "outlet_centre");
      f.pipe_length = r.number("pipe_length", 0.0);
      f.segments = int(r.number("segments", 48));
      if (!(f.outlet_diameter > 0)) throw core::InputError(r.where("outlet_diameter"), "must be > 0");
      if (!(f.top_diameter > f.outlet_diameter)) throw core::InputError(r.where("top_diameter"), "must exceed outlet_diameter");
      if (!(f.height > 0)) throw core::InputError(r.where("height"), "must be > 0");
      if (f.pipe_length < 0) throw core::InputError(r.where("pipe_length"), "must be >= 0");
      if (f.segments < 8 || f.segments > 1024) throw core::InputError(r.where("segments"), "must be 8..1024");
      add_mesh(m, geometry::funnel_mesh(f), mat, "funnel " + std::to_string(idx - 1));
    } else {
      throw core::InputError(r.where("type"), "expected \"plane\", \"box\", \"mesh\" or \"funnel\", got \"" + type + "\"");
    }
    r.reject_unknown();
  }

  // [[particle]]
  idx = 0;
  for (const auto* t : tables(root, "particle", file)) {
    TableReader r(*t, file, "particle[" + std::to_string(idx++) + "].");
    dem::InitialBody b;
    const std::string shape = r.text("shape");
    auto it = shapes.find(shape);
    if (it == shapes.end()) throw core::InputError(r.where("shape"), "unknown shape '" + shape + "'");
    b.shape = it->second;
    b.position = vec3(r, "position");
    b.velocity = vec3(r, "velocity", Vec3::Zero());
    b.angular_velocity = vec3(r, "angular_velocity", Vec3::Zero());
    if (r.has("orientation")) {
      const auto q = r.numbers("orientation", 4);
      const dem::Quat quat(q[0], q[1], q[2], q[3]);
      if (!(quat.norm() > 0)) throw core::InputError(r.where("orientation"), "quaternion [w, x, y, z] must not be zero");
      b.orientation = quat.normalized();
    }
    // [[particle]] position is the centre of mass; orientation turns the shape as written
    b.orientation = (b.orientation * m.shapes[b.shape].written_frame).normalized();
    r.reject_unknown();
    if ((b.position.array() < m.domain_min.array()).any() || (b.position.array() > m.domain_max.array()).any())
      throw core::InputError(r.where("position"), "outside simulation.domain");
    m.bodies.push_back(b);
  }

  // every material pair that can meet needs an interaction
  std::set<int> particle_materials;
  for (const auto& sh : m.shapes) particle_materials.insert(sh.material);
  for (int a : particle_materials) {
    for (int b : particle_materials)
      if (!have[a * nm + b])
        throw core::InputError(file, "missing [[interaction]] for materials [\"" + m.materials[a].name + "\", \"" +
                                         m.materials[b].name + "\"]");
    for (int w : wall_materials)
      if (!have[a * nm + w])
        throw core::InputError(file, "missing [[interaction]] for materials [\"" + m.materials[a].name + "\", \"" +
                                         m.materials[w].name + "\"] (particle and wall)");
  }

  // time step from the smallest Rayleigh time of any sphere
  double tr = 1e300, rmax = 0, rmin = 1e300;
  for (const auto& sh : m.shapes)
    for (double r : sh.radii) {
      tr = std::min(tr, dem::rayleigh_time(r, m.materials[sh.material]));
      rmax = std::max(rmax, r);
      rmin = std::min(rmin, r);
    }
  if (m.shapes.empty()) throw core::InputError(file, "needs at least one [[shape]]");
  m.rayleigh_time = tr;
  m.time_step_auto = dt_auto;
  m.time_step = dt_auto ? m.rayleigh_fraction * tr : dt_user;
  if (!dt_auto && dt_user > 0.3 * tr) {
    std::ostringstream w;
    w << "time_step " << dt_user << " s is " << 100 * dt_user / tr << " % of the smallest Rayleigh time (" << tr
      << " s); above 30 % contacts are poorly resolved";
    m.warnings.push_back(w.str());
  }
  if (!skin_given) m.skin = 0.5 * rmax;

  // [output]
  if (const toml::table* out = table(root, "output", file)) {
    TableReader r(*out, file, "output.");
    m.output_directory = r.text("directory", m.output_directory);
    m.snapshot_every = r.number("snapshot_every", 0.0);
    m.checkpoint_every = r.number("checkpoint_every", 0.0);
    r.reject_unknown();
    if (m.snapshot_every < 0) throw core::InputError(r.where("snapshot_every"), "must be >= 0");
    if (m.checkpoint_every < 0) throw core::InputError(r.where("checkpoint_every"), "must be >= 0");
    if (m.checkpoint_every > 0) m.warnings.push_back("output.checkpoint_every: checkpoints are not written by this version yet");
  }
  return m;
}

toml::table parse(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw core::InputError(name + ":" + std::to_string(e.source().begin.line), std::string(e.description()));
  }
}

}  // namespace

dem::Model load_scenario(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw core::InputError(file, "no such scenario file");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return compile(parse(ss.str(), file), file, path.parent_path());
}

dem::Model compile_scenario_text(const std::string& text, const std::string& name, const std::filesystem::path& base) {
  return compile(parse(text, name), name, base);
}

}  // namespace scenario
