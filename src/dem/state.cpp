#include "dem/state.hpp"

#include "dem/factory.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

std::size_t State::n_alive() const {
  std::size_t n = 0;
  for (char a : alive) n += a != 0;
  return n;
}

void add_body(const Model& model, State& s, const InitialBody& init, std::int64_t id) {
  const Shape& shape = model.shapes[init.shape];
  if (s.first_sphere.empty()) s.first_sphere.push_back(0);
  const auto b = static_cast<std::int32_t>(s.position.size());
  s.body_id.push_back(id);
  s.body_shape.push_back(init.shape);
  s.alive.push_back(1);
  s.position.push_back(init.position);
  s.velocity.push_back(init.velocity);
  s.orientation.push_back(init.orientation.normalized());
  const Eigen::Matrix3d r = s.orientation.back().toRotationMatrix();
  s.angular_momentum.push_back(r * shape.inertia.cwiseProduct(r.transpose() * init.angular_velocity));
  s.angular_velocity.push_back(init.angular_velocity);
  s.force.push_back(Vec3::Zero());
  s.torque.push_back(Vec3::Zero());
  s.body_mass.push_back(shape.mass);
  s.body_inertia_min.push_back(shape.inertia.minCoeff());
  for (std::size_t k = 0; k < shape.radii.size(); ++k) {
    s.sphere_body.push_back(b);
    s.sphere_index.push_back(static_cast<std::int32_t>(k));
    s.sphere_radius.push_back(shape.radii[k]);
    s.sphere_material.push_back(shape.material);
    s.sphere_position.push_back(init.position + r * shape.offsets[k]);
    s.sphere_force.push_back(Vec3::Zero());
    s.sphere_torque.push_back(Vec3::Zero());
  }
  s.first_sphere.push_back(static_cast<std::int32_t>(s.sphere_body.size()));
}

void reserve_state(State& s, std::size_t bodies, std::size_t spheres) {
  for (auto* v : {&s.position, &s.velocity, &s.angular_momentum, &s.angular_velocity, &s.force, &s.torque}) v->reserve(bodies);
  s.body_id.reserve(bodies);
  s.body_shape.reserve(bodies);
  s.body_mass.reserve(bodies);
  s.body_inertia_min.reserve(bodies);
  s.alive.reserve(bodies);
  s.orientation.reserve(bodies);
  s.first_sphere.reserve(bodies + 1);
  for (auto* v : {&s.sphere_position, &s.sphere_force, &s.sphere_torque}) v->reserve(spheres);
  s.sphere_body.reserve(spheres);
  s.sphere_index.reserve(spheres);
  s.sphere_radius.reserve(spheres);
  s.sphere_material.reserve(spheres);
}

State initial_state(const Model& model) {
  State s;
  s.first_sphere.push_back(0);
  for (const auto& b : model.bodies) add_body(model, s, b, s.next_body_id++);
  init_factories(model, s);
  return s;
}

double max_body_speed(const State& s) {
  double v2 = 0;
  for (std::size_t b = 0; b < s.n_bodies(); ++b)
    if (s.alive[b]) v2 = std::max(v2, s.velocity[b].squaredNorm());
  return std::sqrt(v2);
}

double kinetic_energy(const Model& model, const State& s) {
  double e = 0;
  for (std::size_t b = 0; b < s.n_bodies(); ++b) {
    if (!s.alive[b]) continue;
    const Shape& shape = model.shapes[s.body_shape[b]];
    e += 0.5 * shape.mass * s.velocity[b].squaredNorm();
    const Eigen::Matrix3d r = s.orientation[b].toRotationMatrix();
    const Vec3 l = r.transpose() * s.angular_momentum[b];
    e += 0.5 * l.cwiseQuotient(shape.inertia).dot(l);
  }
  return e;
}

}  // namespace dem

namespace dem {

std::size_t state_bytes(const State& s) {
  std::size_t n = 0;
  auto add = [&](const auto& v) { n += v.capacity() * sizeof(v[0]); };
  add(s.body_id), add(s.body_shape), add(s.alive), add(s.position), add(s.velocity), add(s.orientation);
  add(s.angular_momentum), add(s.angular_velocity), add(s.force), add(s.torque), add(s.body_mass);
  add(s.body_inertia_min), add(s.first_sphere), add(s.sphere_body), add(s.sphere_index), add(s.sphere_radius);
  add(s.sphere_material), add(s.sphere_position), add(s.sphere_force), add(s.sphere_torque);
  const auto& l = s.neighbours;
  add(l.start), add(l.partner), add(l.history.tangential), add(l.history.rolling), add(l.touching), add(l.touching_end), add(l.force), add(l.torque_j), add(l.gather_start);
  add(l.gather), add(l.wall_history.tangential), add(l.wall_history.rolling), add(l.wall_mask), add(l.position_at_build), add(l.half_skin), add(l.mesh_start), add(l.mesh_candidate);
  add(l.mesh_slot_key), add(l.mesh_slot_history), add(l.tri_cell_start), add(l.tri_cell_item), add(l.cell_range), add(l.occupied_cells);
  for (const auto& v : l.row_blocks.found) add(v);
  for (const auto& v : l.body_blocks.found) add(v);
  add(l.body_start), add(l.body_partner), add(l.body_reach), add(l.body_cell_range), add(l.body_cell), add(l.body_cell_body), add(l.body_occupied_cells);
  add(l.cell_sphere), add(l.sphere_cell), add(l.fill), add(l.next_start), add(l.next_partner), add(l.next_history.tangential);
  add(l.next_history.rolling);
  add(l.next_touching), add(l.old_sphere), add(l.share_body), add(l.share_inner_body), add(l.share_cross_sphere), add(l.share_crossed), add(l.share_fraction);
  add(l.share_seconds), add(l.share_body_cost), add(l.share_far_partner);
  add(l.boundary), add(l.batches);
  return n;
}

namespace {
// a CSR index array: n + 1 non-decreasing offsets from 0 to `items`
bool csr_ok(const std::vector<std::int32_t>& start, std::size_t n, std::size_t items) {
  if (start.size() != n + 1 || start.front() != 0 || std::size_t(start.back()) != items) return false;
  for (std::size_t k = 0; k < n; ++k)
    if (start[k + 1] < start[k]) return false;
  return true;
}
template <class V>
bool all_below(const V& v, std::size_t n) {
  for (const auto x : v)
    if (x < 0 || std::size_t(x) >= n) return false;
  return true;
}
}  // namespace

std::string check_state(const Model& m, const State& s) {
  const std::size_t nb = s.n_bodies(), ns = s.n_spheres();
  for (std::size_t len : {s.body_id.size(), s.body_shape.size(), s.alive.size(), s.velocity.size(), s.orientation.size(),
                          s.angular_momentum.size(), s.angular_velocity.size(), s.force.size(), s.torque.size(),
                          s.body_mass.size(), s.body_inertia_min.size()})
    if (len != nb) return "body arrays of different lengths";
  for (std::size_t len : {s.sphere_index.size(), s.sphere_radius.size(), s.sphere_material.size(), s.sphere_position.size(),
                          s.sphere_force.size(), s.sphere_torque.size()})
    if (len != ns) return "sphere arrays of different lengths";
  if (!all_below(s.body_shape, m.shapes.size())) return "a body's shape is not one of the scenario's";
  if (!(std::isfinite(s.time) && s.time >= 0 && s.steps >= 0)) return "its time or step count is not a valid number";
  auto finite = [](const auto& vs) {
    return std::all_of(vs.begin(), vs.end(), [](const auto& v) { return v.allFinite(); });
  };
  if (!finite(s.position) || !finite(s.velocity) || !finite(s.angular_momentum) || !finite(s.angular_velocity) ||
      !finite(s.sphere_position) || !std::all_of(s.orientation.begin(), s.orientation.end(), [](const Quat& q) { return std::abs(q.norm() - 1) < 1e-6; }))
    return "a body's or sphere's position, velocity or orientation is not a finite number (or not a unit quaternion)";
  if (!std::all_of(s.sphere_radius.begin(), s.sphere_radius.end(), [](double r) { return std::isfinite(r) && r > 0; }) ||
      !std::all_of(s.body_mass.begin(), s.body_mass.end(), [](double v) { return std::isfinite(v) && v > 0; }))
    return "a sphere's radius or a body's mass is not a positive number";
  if (!csr_ok(s.first_sphere, nb, ns)) return "the bodies' first spheres are out of range";
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& shape = m.shapes[std::size_t(s.body_shape[b])];
    if (std::size_t(s.first_sphere[b + 1] - s.first_sphere[b]) != shape.radii.size()) return "a body has another number of spheres than its shape";
    for (std::int32_t k = s.first_sphere[b]; k < s.first_sphere[b + 1]; ++k)
      if (std::size_t(s.sphere_body[std::size_t(k)]) != b || !(s.sphere_index[std::size_t(k)] >= 0) ||
          std::size_t(s.sphere_index[std::size_t(k)]) >= shape.radii.size())
        return "a sphere's body or template slot is out of range";
  }
  if (!all_below(s.sphere_material, m.materials.size())) return "a sphere's material is not one of the scenario's";
  const auto& nl = s.neighbours;
  if (!nl.start.empty()) {
    if (!csr_ok(nl.start, ns, nl.partner.size()) || !all_below(nl.partner, ns)) return "a neighbour list partner is out of range";
    for (std::size_t len : {nl.history.tangential.size(), nl.touching.size(), nl.force.size(), nl.torque_j.size()})
      if (len != nl.partner.size()) return "neighbour list arrays of different lengths";
    // a rolling spring per pair and per wall slot where the laws keep one, none otherwise
    const bool rolling = keeps_rolling_history(m.pair_laws);
    if (nl.history.rolling.size() != (rolling ? nl.partner.size() : 0)) return "neighbour list arrays of different lengths";
    if (!nl.gather_start.empty() && (!csr_ok(nl.gather_start, ns, nl.gather.size()) || !all_below(nl.gather, nl.partner.size())))
      return "the neighbour list's reverse index is out of range";
    if (nl.wall_mask.size() != ns || nl.position_at_build.size() != ns) return "neighbour list arrays of different lengths";
    // per-sphere skins: one for every sphere, none (one skin for all), finite and not negative
    if (!nl.half_skin.empty() &&
        (nl.half_skin.size() != ns || !std::all_of(nl.half_skin.begin(), nl.half_skin.end(), [](double h) { return h >= 0 && h < 1e300; })))
      return "per-sphere skins of the wrong length or value";
    if (!nl.mesh_start.empty() && (!csr_ok(nl.mesh_start, ns, nl.mesh_candidate.size()) ||
                                   !all_below(nl.mesh_candidate, m.mesh_triangles.size())))
      return "a mesh candidate is out of range";
    if (!nl.mesh_slot_key.empty() && (nl.mesh_slot_key.size() != ns * kMeshSlots || nl.mesh_slot_history.size() != ns * kMeshSlots))
      return "mesh history slots of the wrong size";
    // the walls' contact memory, read by the steps until the next build: one slot per sphere
    // and wall, and no mask bit for a missing wall
    const std::size_t n_walls = m.planes.size() + m.rects.size();
    if (nl.wall_history.tangential.size() != ns * n_walls || nl.wall_history.rolling.size() != (rolling ? ns * n_walls : 0))
      return "wall contact history of the wrong size";
    if (n_walls < 64 && std::any_of(nl.wall_mask.begin(), nl.wall_mask.end(), [&](std::uint64_t w) { return (w >> n_walls) != 0; }))
      return "a sphere's wall mask names a wall the scenario does not have";
  }
  if (s.factories.size() != m.factories.size()) return "another number of factories than the scenario's";
  for (std::size_t f = 0; f < s.factories.size(); ++f)
    if (s.factories[f].remaining.size() != m.factories[f].shapes.size()) return "a factory's mix differs from the scenario's";
  return "";
}

}  // namespace dem
