#include "scenario/scenario.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/assets.hpp"
#include "core/text.hpp"
#include "geometry/clump_mass.hpp"
#include "geometry/mesh.hpp"
#include "scenario/scenario_files.hpp"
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

}  // namespace

std::filesystem::path resolve_path(const std::string& rel, const std::filesystem::path& base) {
  const std::filesystem::path p(rel);
  if (p.is_absolute() || std::filesystem::exists(base / p)) return base / p;
  // paths like "assets/clumps/taed-5.toml" or "clumps/taed-5.toml" from the shipped assets
  const auto assets = core::assets_dir();
  if (std::filesystem::exists(assets.parent_path() / p)) return assets.parent_path() / p;
  if (std::filesystem::exists(assets / p)) return assets / p;
  return base / p;
}

namespace {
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

// `include = ["materials/paper-clumped.toml", ...]`: the [[material]], [[interaction]],
// [[shape]] and [[wall]] tables of each file count after the scenario's own (errors in
// them name the included file). Paths are relative to the scenario, else to assets/.
}  // namespace

std::vector<toml::table> load_includes(const toml::table& root, const std::string& file, const std::filesystem::path& base) {
  std::vector<toml::table> parts;
  const toml::node* inc = root.get("include");
  if (!inc) return parts;
  const std::string where = file + ":" + std::to_string(inc->source().begin.line) + ": include";
  const auto* list = inc->as_array();
  if (!list) throw core::InputError(where, "expected a list of file names");
  for (const auto& e : *list) {
    const auto name = e.value<std::string>();
    if (!name) throw core::InputError(where, "expected file names (strings)");
    const auto path = resolve_path(*name, base);
    if (!std::filesystem::exists(path)) throw core::InputError(where, "no such file '" + *name + "'");
    parts.push_back(parse(core::read_text_file(path.string(), path.string()), path.string()));
    for (auto&& [k, v] : parts.back()) {
      const std::string key(k.str());
      if (key != "material" && key != "interaction" && key != "shape" && key != "wall")
        throw core::InputError(path.string() + ":" + std::to_string(v.source().begin.line) + ": " + key,
                               "an included file holds only [[material]], [[interaction]], [[shape]] and [[wall]] tables");
      tables(parts.back(), key, path.string());  // checks they are [[key]] tables
    }
  }
  return parts;
}

namespace {
dem::Model compile(const toml::table& root, const std::string& file, const std::filesystem::path& base) {
  dem::Model m;
  m.source = file;
  {
    TableReader top(root, file, "");
    for (const char* k : {"simulation", "material", "interaction", "shape", "wall", "particle", "factory", "stop", "output", "include"})
      top.node(k);
    top.reject_unknown();
  }
  const std::vector<toml::table> included = load_includes(root, file, base);
  // the scenario's own [[key]] tables, then those of each included file
  auto all_tables = [&](const std::string& key) {
    auto out = tables(root, key, file);
    for (const auto& part : included)
      for (const auto* t : tables(part, key, file)) out.push_back(t);
    return out;
  };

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
      if (!(dt_user > 0) || !std::isfinite(dt_user)) throw core::InputError(s.where("time_step"), "must be a finite number > 0");
    } else {
      throw core::InputError(s.where("time_step"), "expected \"auto\" or seconds");
    }
  }
  m.rayleigh_fraction = s.number("rayleigh_fraction", 0.2);
  if (!(m.rayleigh_fraction > 0 && m.rayleigh_fraction <= 1)) throw core::InputError(s.where("rayleigh_fraction"), "must be in (0, 1]");
  m.gravity = vec3(s, "gravity", Vec3(0, 0, -9.81));
  const double seed = s.number("seed", 1);
  if (seed < 0 || seed != std::floor(seed) || seed > 9e15) throw core::InputError(s.where("seed"), "must be a whole number from 0 to 9e15");
  m.seed = static_cast<unsigned long>(seed);
  const double threads = s.number("threads", 0);
  if (threads < 0 || threads != std::floor(threads) || threads > 4096) throw core::InputError(s.where("threads"), "must be a whole number from 0 to 4096");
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
  const bool skin_min_given = s.has("skin_min");
  const std::string skin_min_at = s.where("skin_min");
  if (skin_min_given) {
    m.skin_min = s.number("skin_min");
    if (!(m.skin_min > 0)) throw core::InputError(skin_min_at, "must be > 0");
    const double steps = s.number("skin_steps", 50);
    if (!(steps >= 1 && steps <= 1e6) || steps != std::floor(steps))
      throw core::InputError(s.where("skin_steps"), "must be a whole number of steps from 1 to 1000000");
    m.skin_steps = int(steps);
  } else if (s.has("skin_steps")) {
    throw core::InputError(s.where("skin_steps"), "sets per-sphere skins, which need skin_min");
  }
  m.max_overlap = s.number("max_overlap", 0.05);
  if (!(m.max_overlap > 0 && m.max_overlap < 1)) throw core::InputError(s.where("max_overlap"), "must be in (0, 1)");
  const double max_spheres = s.number("max_spheres", 1e8);
  if (!(max_spheres >= 1)) throw core::InputError(s.where("max_spheres"), "must be >= 1");
  const std::string max_spheres_at = s.where("max_spheres");
  s.reject_unknown();

  // [[material]]
  std::map<std::string, int> materials;
  std::size_t idx = 0;
  for (const auto* t : all_tables("material")) {
    TableReader r(*t, file, "material[" + std::to_string(idx++) + "].");
    dem::Material mat;
    mat.name = r.text("name");
    mat.density = r.number("density");
    mat.shear_modulus = r.modulus("shear_modulus");
    mat.poisson_ratio = r.number("poisson_ratio");
    if (r.has("colour")) {
      const auto c = r.numbers("colour", 3);
      for (int k = 0; k < 3; ++k) {
        if (!(c[k] >= 0 && c[k] <= 255 && c[k] == std::floor(c[k])))
          throw core::InputError(r.where("colour"), "expected [r, g, b] with integers 0..255");
        mat.colour[k] = static_cast<std::uint8_t>(c[k]);
      }
      mat.has_colour = true;
    }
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
  for (const auto* t : all_tables("interaction")) {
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
  for (const auto* t : all_tables("shape")) {
    TableReader r(*t, file, "shape[" + std::to_string(idx++) + "].");
    dem::Shape shape;
    shape.name = r.text("name", "");
    std::string material = r.text("material", "");
    std::vector<geometry::Sphere> spheres;
    if (r.has("file")) {
      if (r.has("spheres")) throw core::InputError(r.where("file"), "give spheres or file, not both");
      const ShapeFile sf = load_shape_file(resolve_path(r.text("file"), base));
      spheres = sf.spheres;
      if (material.empty()) material = sf.material;
      if (shape.name.empty()) shape.name = sf.name;
    } else {
      spheres = r.spheres("spheres");
    }
    if (shape.name.empty()) throw core::InputError(r.where("name"), "missing (a string)");
    if (material.empty()) throw core::InputError(r.where("material"), "missing (the shape's material)");
    if (!r.has("file")) require_one_body(spheres, r.where("spheres"), "shape '" + shape.name + "': its spheres");  // a file checks its own
    shape.material = material_index(materials, material, r.where("material"));
    r.reject_unknown();
    if (shapes.count(shape.name)) throw core::InputError(r.where("name"), "shape '" + shape.name + "' defined twice");
    const auto props = geometry::union_mass_properties(spheres);
    const auto principal = geometry::to_principal_frame(spheres, props);
    const double rho = m.materials[shape.material].density;
    shape.volume = props.volume;
    shape.mass = props.volume * rho;
    shape.inertia = props.principal_inertia * rho;
    shape.inv_mass = 1 / shape.mass;
    shape.inv_inertia = shape.inertia.cwiseInverse();
    for (const auto& sp : principal) {
      shape.offsets.push_back(sp.centre);
      shape.radii.push_back(sp.radius);
      shape.bounding_radius = std::max(shape.bounding_radius, sp.centre.norm() + sp.radius);
    }
    shape.isotropic = shape.inertia.maxCoeff() - shape.inertia.minCoeff() <= 1e-12 * shape.inertia.maxCoeff();
    shape.ball = shape.isotropic && shape.offsets.size() == 1 && shape.offsets[0].isZero();
    shape.written_frame = dem::Quat(props.axes);
    shape.written_com = props.centre_of_mass;
    shapes[shape.name] = int(m.shapes.size());
    m.shapes.push_back(shape);
  }

  // [[wall]]
  std::set<int> wall_materials;
  idx = 0;
  for (const auto* t : all_tables("wall")) {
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
      if (!m.has_container) {
        m.has_container = true;
        m.container_min = lo;
        m.container_max = hi;
      }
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
      auto mesh = geometry::load_stl(resolve_path(stl, base), scale);
      if (r.has("translate")) mesh.translate(vec3(r, "translate"));
      add_mesh(m, mesh, mat, stl);
    } else if (type == "funnel") {
      geometry::FunnelSpec f;
      f.top_diameter = r.number("top_diameter");
      f.outlet_diameter = r.number("outlet_diameter");
      f.height = r.number("height");
      f.outlet_centre = vec3(r, "outlet_centre");
      f.pipe_length = r.number("pipe_length", 0.0);
      f.segments = int(core::whole_number(r.number("segments", 48), r.where("segments"), "segments", 8, 1024));
      if (!(f.outlet_diameter > 0)) throw core::InputError(r.where("outlet_diameter"), "must be > 0");
      if (!(f.top_diameter > f.outlet_diameter)) throw core::InputError(r.where("top_diameter"), "must exceed outlet_diameter");
      if (!(f.height > 0)) throw core::InputError(r.where("height"), "must be > 0");
      if (f.pipe_length < 0) throw core::InputError(r.where("pipe_length"), "must be >= 0");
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

  // [[factory]]
  idx = 0;
  double spheres = 0;
  for (const auto& b : m.bodies) spheres += double(m.shapes[b.shape].radii.size());
  if (spheres > max_spheres)
    throw core::InputError(max_spheres_at, "the particles hold " + std::to_string(std::int64_t(spheres)) + " spheres, more than simulation.max_spheres");
  for (const auto* t : tables(root, "factory", file)) {
    TableReader r(*t, file, "factory[" + std::to_string(idx++) + "].");
    dem::Factory f;
    const toml::node* reg = r.node("region");
    if (!reg || !reg->is_table()) throw core::InputError(r.where("region"), "missing { type = \"box\" | \"cylinder\", ... }");
    {
      TableReader g(*reg->as_table(), file, r.where("region").substr(r.where("region").rfind(' ') + 1) + ".");
      const std::string type = g.text("type");
      if (type == "box") {
        f.region.kind = dem::InsertionRegion::Kind::Box;
        f.region.min = vec3(g, "min");
        f.region.max = vec3(g, "max");
        if (!((f.region.max - f.region.min).array() > 0).all()) throw core::InputError(g.where("max"), "must exceed min on every axis");
      } else if (type == "cylinder") {
        f.region.kind = dem::InsertionRegion::Kind::Cylinder;
        f.region.base = vec3(g, "base");
        f.region.axis = vec3(g, "axis", Vec3(0, 0, 1));
        if (!(f.region.axis.norm() > 0)) throw core::InputError(g.where("axis"), "must not be zero");
        f.region.axis.normalize();
        f.region.radius = g.number("radius");
        f.region.height = g.number("height");
        if (!(f.region.radius > 0)) throw core::InputError(g.where("radius"), "must be > 0");
        if (!(f.region.height > 0)) throw core::InputError(g.where("height"), "must be > 0");
      } else {
        throw core::InputError(g.where("type"), "expected \"box\" or \"cylinder\"");
      }
      g.reject_unknown();
    }
    // the region must lie inside the domain
    {
      Vec3 lo, hi;
      f.region.bounds(lo, hi);
      if ((lo.array() < m.domain_min.array()).any() || (hi.array() > m.domain_max.array()).any())
        throw core::InputError(r.where("region"), "the region reaches outside simulation.domain");
    }
    // mix: counts, or volume/mass fractions with a total
    const toml::node* mixn = r.node("mix");
    if (!mixn || !mixn->is_array_of_tables()) throw core::InputError(r.where("mix"), "expected [{ shape = \"...\", count = N }, ...]");
    std::string kind;
    std::vector<double> amount;
    std::size_t k = 0;
    for (const auto& e : *mixn->as_array()) {
      TableReader item(*e.as_table(), file, "factory[" + std::to_string(idx - 1) + "].mix[" + std::to_string(k++) + "].");
      const std::string shape = item.text("shape");
      auto it = shapes.find(shape);
      if (it == shapes.end()) throw core::InputError(item.where("shape"), "unknown shape '" + shape + "'");
      f.shapes.push_back(it->second);
      std::string this_kind;
      for (const char* key : {"count", "volume_fraction", "mass_fraction"})
        if (item.has(key)) {
          if (!this_kind.empty()) throw core::InputError(item.where(key), "give one of count, volume_fraction, mass_fraction");
          this_kind = key;
        }
      if (this_kind.empty()) throw core::InputError(item.where("count"), "missing (count, volume_fraction or mass_fraction)");
      if (!kind.empty() && kind != this_kind) throw core::InputError(item.where(this_kind), "every mix entry must use " + kind);
      kind = this_kind;
      const double v = item.number(this_kind);
      if (!(v >= 0) || (kind == "count" && v != std::floor(v))) throw core::InputError(item.where(this_kind), "must be a whole number >= 0");
      amount.push_back(v);
      item.reject_unknown();
    }
    if (kind == "count") {
      for (double a : amount) f.counts.push_back(static_cast<std::int64_t>(a));
      for (const char* key : {"total_count", "total_mass", "total_volume"})
        if (r.has(key)) throw core::InputError(r.where(key), "not used with counts in the mix");
    } else {
      double fsum = 0;
      for (double a : amount) fsum += a;
      if (!(std::abs(fsum - 1) < 1e-6)) throw core::InputError(r.where("mix"), kind + "s must add up to 1");
      const bool by_mass = kind == "mass_fraction";
      // per shape: mass and volume of one body; what one unit of fraction means per body
      std::vector<double> per_body;  // mass or volume of one body, matching the fraction kind
      double mix_density_inv = 0, mix_density = 0;  // for converting totals
      for (std::size_t q = 0; q < f.shapes.size(); ++q) {
        const auto& sh = m.shapes[f.shapes[q]];
        per_body.push_back(by_mass ? sh.mass : sh.volume);
        const double rho = sh.mass / sh.volume;
        mix_density_inv += amount[q] / rho;  // mass fractions: 1/ρ_mix
        mix_density += amount[q] * rho;      // volume fractions: ρ_mix
      }
      double total;  // total mass (by_mass) or volume
      if (r.has("total_count")) {
        const double n = r.number("total_count");
        if (!(n > 0)) throw core::InputError(r.where("total_count"), "must be > 0");
        double per = 0;
        for (std::size_t q = 0; q < amount.size(); ++q) per += amount[q] / per_body[q];
        total = n / per;
      } else if (r.has("total_mass")) {
        total = r.number("total_mass");
        if (!(total > 0)) throw core::InputError(r.where("total_mass"), "must be > 0");
        if (!by_mass) total /= mix_density;
      } else if (r.has("total_volume")) {
        total = r.number("total_volume");
        if (!(total > 0)) throw core::InputError(r.where("total_volume"), "must be > 0");
        if (by_mass) total /= mix_density_inv;
      } else {
        throw core::InputError(r.where("mix"), "fractions need total_count, total_mass or total_volume");
      }
      for (std::size_t q = 0; q < amount.size(); ++q) f.counts.push_back(std::llround(amount[q] * total / per_body[q]));
    }
    if (f.total() <= 0) throw core::InputError(r.where("mix"), "inserts no bodies");
    const toml::node* rate = r.node("rate");
    if (!rate) throw core::InputError(r.where("rate"), "missing (bodies per second, or \"once\")");
    if (auto t = rate->value<std::string>()) {
      if (*t != "once") throw core::InputError(r.where("rate"), "expected bodies per second or \"once\"");
      f.once = true;
    } else if (auto v = rate->value<double>()) {
      if (!(*v > 0) || !std::isfinite(*v)) throw core::InputError(r.where("rate"), "must be a finite number > 0");
      f.rate = *v;
    } else {
      throw core::InputError(r.where("rate"), "expected bodies per second or \"once\"");
    }
    f.velocity = vec3(r, "velocity", Vec3::Zero());
    const std::string orient = r.text("orientation", "random");
    if (orient != "random" && orient != "fixed") throw core::InputError(r.where("orientation"), "expected \"random\" or \"fixed\"");
    f.random_orientation = orient == "random";
    f.start = r.number("start", 0.0);
    f.insert_every = r.number("insert_every", 1e-3);
    f.max_attempts = int(core::whole_number(r.number("max_attempts", 500), r.where("max_attempts"), "max_attempts", 1, 1000000000));
    f.give_up_after = r.number("give_up_after", 1.0);
    if (f.start < 0) throw core::InputError(r.where("start"), "must be >= 0");
    if (!(f.insert_every > 0)) throw core::InputError(r.where("insert_every"), "must be > 0");
    if (!(f.give_up_after > 0)) throw core::InputError(r.where("give_up_after"), "must be > 0");
    r.reject_unknown();
    m.factories.push_back(f);
    // every sphere the run will hold, counted before anything is allocated for them
    for (std::size_t q = 0; q < f.shapes.size(); ++q) spheres += double(f.counts[q]) * double(m.shapes[f.shapes[q]].radii.size());
    if (spheres > max_spheres) {
      std::ostringstream msg;
      msg << "the particles and factories so far add up to " << spheres << " spheres, more than simulation.max_spheres = "
          << max_spheres << " (raise it where the machine has the memory)";
      throw core::InputError(r.where("mix"), msg.str());
    }
  }

  // [stop]
  if (const toml::table* stop = table(root, "stop", file)) {
    TableReader r(*stop, file, "stop.");
    if (const toml::node* st = r.node("settled")) {
      if (!st->is_table()) throw core::InputError(r.where("settled"), "expected { kinetic_energy_per_body = J, ... }");
      TableReader q(*st->as_table(), file, "stop.settled.");
      m.settled.enabled = true;
      m.settled.kinetic_energy_per_body = q.number("kinetic_energy_per_body");
      m.settled.hold = q.number("for", 0.01);
      m.settled.max_speed = q.number("max_speed", 0.0);
      if (q.has("max_speed") && !(m.settled.max_speed > 0)) throw core::InputError(q.where("max_speed"), "must be > 0");
      if (const toml::node* a = q.node("after_insertion")) {
        if (!a->is_boolean()) throw core::InputError(q.where("after_insertion"), "expected true or false");
        m.settled.after_insertion = *a->value<bool>();
      }
      q.reject_unknown();
      if (!(m.settled.kinetic_energy_per_body > 0)) throw core::InputError(q.where("kinetic_energy_per_body"), "must be > 0");
      if (m.settled.hold < 0) throw core::InputError(q.where("for"), "must be >= 0");
    }
    r.reject_unknown();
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
  for (const auto& sh : m.shapes)
    if (!std::isfinite(m.materials[sh.material].shear_modulus))
      throw core::InputError(file, "material '" + m.materials[sh.material].name + "' of shape '" + sh.name +
                                       "': shear_modulus = inf is for rigid walls; a particle needs a finite one");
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
  if (!skin_min_given) {
    m.skin_min = m.skin;
  } else if (m.skin_min > m.skin) {
    std::ostringstream e;
    e << "is " << m.skin_min << " m, above the largest skin (skin = " << m.skin << " m" << (skin_given ? "" : ", half the largest radius")
      << ")";
    throw core::InputError(skin_min_at, e.str());
  }
  // a run that could never end: more steps than any machine takes (e.g. a time step of 1e-300 s,
  // a duration of 1e300 s, a modulus that makes the Rayleigh time vanish)
  constexpr double kMaxSteps = 1e12;
  if (!(m.time_step > 0) || m.duration / m.time_step > kMaxSteps) {
    std::ostringstream w;
    w << "simulation.duration " << m.duration << " s at a time step of " << m.time_step << " s is " << m.duration / m.time_step
      << " steps, more than " << kMaxSteps << " (check duration, time_step and the materials' shear moduli)";
    // blame a given time step far below the auto one, else the duration
    const bool tiny_step = !dt_auto && dt_user < 1e-3 * m.rayleigh_fraction * tr;
    throw core::InputError(s.where(tiny_step ? "time_step" : "duration"), w.str());
  }

  // [output]
  if (const toml::table* out = table(root, "output", file)) {
    TableReader r(*out, file, "output.");
    m.output_directory = r.text("directory", m.output_directory);
    m.snapshot_every = r.number("snapshot_every", 0.0);
    m.checkpoint_every = r.number("checkpoint_every", 0.0);
    r.reject_unknown();
    if (m.snapshot_every < 0) throw core::InputError(r.where("snapshot_every"), "must be >= 0");
    if (m.snapshot_every > 0 && m.snapshot_every < m.time_step) {
      std::ostringstream w;
      w << "is shorter than the time step (" << m.time_step << " s): a snapshot every step; give 0 for none, or longer";
      throw core::InputError(r.where("snapshot_every"), w.str());
    }
    if (m.checkpoint_every < 0) throw core::InputError(r.where("checkpoint_every"), "must be >= 0");
  }
  return m;
}

}  // namespace

toml::table parse(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw core::InputError(name + ":" + std::to_string(e.source().begin.line), std::string(e.description()));
  }
}

dem::Model load_scenario(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw core::InputError(file, "no such scenario file");
  return compile(parse(core::read_text_file(file, file), file), file, path.parent_path());
}

dem::Model compile_scenario_text(const std::string& text, const std::string& name, const std::filesystem::path& base) {
  return compile(parse(text, name), name, base);
}

}  // namespace scenario
