#include "snapshot/from_state.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace snapshot {

namespace {
// Live bodies in id order: the engine keeps them in cell order, which moves as they move.
std::vector<std::size_t> by_id(const dem::State& s) {
  std::vector<std::size_t> order;
  for (std::size_t b = 0; b < s.n_bodies(); ++b)
    if (s.alive[b]) order.push_back(b);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.body_id[a] < s.body_id[b]; });
  return order;
}
}  // namespace

Snapshot skeleton(const dem::Model& model) {
  Snapshot snap;
  snap.has_container = model.has_container;
  for (int k = 0; k < 3; ++k) {
    snap.container_min[k] = model.container_min[k];
    snap.container_max[k] = model.container_max[k];
  }
  for (const auto& m : model.materials) snap.materials.push_back({m.name, m.density, m.has_colour, m.colour});
  for (const auto& sh : model.shapes) {
    ShapeInfo info;
    info.name = sh.name;
    info.material = static_cast<std::uint32_t>(sh.material);
    info.mass = sh.mass;
    info.inertia = {sh.inertia.x(), sh.inertia.y(), sh.inertia.z()};
    for (std::size_t k = 0; k < sh.radii.size(); ++k)
      info.spheres.push_back({sh.offsets[k].x(), sh.offsets[k].y(), sh.offsets[k].z(), sh.radii[k]});
    snap.shapes.push_back(info);
  }
  return snap;
}

Snapshot from_state(const dem::Model& model, const dem::State& s) {
  Snapshot snap = skeleton(model);
  snap.time = s.time;
  snap.step = s.steps;
  for (std::size_t b : by_id(s)) {
    BodyInfo info;
    info.id = s.body_id[b];
    info.shape = static_cast<std::uint32_t>(s.body_shape[b]);
    const auto& q = s.orientation[b];
    info.position = {s.position[b].x(), s.position[b].y(), s.position[b].z()};
    info.orientation = {q.w(), q.x(), q.y(), q.z()};
    info.velocity = {s.velocity[b].x(), s.velocity[b].y(), s.velocity[b].z()};
    info.angular_velocity = {s.angular_velocity[b].x(), s.angular_velocity[b].y(), s.angular_velocity[b].z()};
    snap.bodies.push_back(info);
  }
  return snap;
}

std::string final_csv(const dem::Model& model, const dem::State& s) {
  std::ostringstream o;
  o << "id,shape,material,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n";
  char line[512];
  for (std::size_t b : by_id(s)) {
    const auto& sh = model.shapes[s.body_shape[b]];
    const dem::Quat q = s.orientation[b] * sh.written_frame.conjugate();
    const auto &p = s.position[b], &v = s.velocity[b], &w = s.angular_velocity[b];
    std::snprintf(line, sizeof line, "%lld,%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  static_cast<long long>(s.body_id[b]), sh.name.c_str(), model.materials[sh.material].name.c_str(), p.x(),
                  p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
    o << line;
  }
  return o.str();
}

}  // namespace snapshot
