#include "dem/factory.hpp"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"

namespace dem {

std::uint64_t Xoshiro::next() {
  auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

void Xoshiro::seed(std::uint64_t* state, std::uint64_t seed) {
  for (int i = 0; i < 4; ++i) {
    seed += 0x9e3779b97f4a7c15ull;
    std::uint64_t z = seed;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    state[i] = z ^ (z >> 31);
  }
}

namespace {

// Uniform random rotation (Shoemake 1992).
Quat random_rotation(Xoshiro& g) {
  const double u1 = g.uniform(), u2 = 2 * M_PI * g.uniform(), u3 = 2 * M_PI * g.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized();
}

// A random centre for a body of bounding radius br wholly inside the region.
bool random_centre(const InsertionRegion& r, double br, Xoshiro& g, Vec3& out) {
  if (r.kind == InsertionRegion::Kind::Box) {
    const Vec3 lo = r.min + Vec3::Constant(br), hi = r.max - Vec3::Constant(br);
    if (((hi - lo).array() < 0).any()) return false;
    out = lo + (hi - lo).cwiseProduct(Vec3(g.uniform(), g.uniform(), g.uniform()));
    return true;
  }
  const double rr = r.radius - br, h0 = br, h1 = r.height - br;
  if (rr < 0 || h1 < h0) return false;
  const Vec3 u = r.axis.unitOrthogonal(), v = r.axis.cross(u);
  const double rad = rr * std::sqrt(g.uniform()), ang = 2 * M_PI * g.uniform();
  out = r.base + r.axis * (h0 + (h1 - h0) * g.uniform()) + u * (rad * std::cos(ang)) + v * (rad * std::sin(ang));
  return true;
}

// Spheres near the region, hashed by cell, for overlap checks during one insertion round.
struct SphereHash {
  double cell;
  std::unordered_map<std::int64_t, std::vector<std::pair<Vec3, double>>> cells;
  std::int64_t key(int i, int j, int k) const {
    return (std::int64_t(i) * 73856093) ^ (std::int64_t(j) * 19349663) ^ (std::int64_t(k) * 83492791);
  }
  std::array<int, 3> at(const Vec3& p) const {
    return {int(std::floor(p.x() / cell)), int(std::floor(p.y() / cell)), int(std::floor(p.z() / cell))};
  }
  void add(const Vec3& p, double r) {
    const auto c = at(p);
    cells[key(c[0], c[1], c[2])].push_back({p, r});
  }
  bool overlaps(const Vec3& p, double r) const {
    const auto c = at(p);
    for (int k = -1; k <= 1; ++k)
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          auto it = cells.find(key(c[0] + i, c[1] + j, c[2] + k));
          if (it == cells.end()) continue;
          for (const auto& [q, rq] : it->second)
            if ((q - p).squaredNorm() < (r + rq) * (r + rq)) return true;
        }
    return false;
  }
};


}  // namespace

void init_factories(const Model& model, State& s) {
  s.factories.clear();
  std::size_t bodies = s.n_bodies(), spheres = s.n_spheres();
  for (std::size_t f = 0; f < model.factories.size(); ++f) {
    const Factory& fac = model.factories[f];
    FactoryState fs;
    fs.remaining = fac.counts;
    fs.next_time = fac.start;
    fs.last_placement = fac.start;
    Xoshiro::seed(fs.rng_state, model.seed * 1000003ull + f);
    s.factories.push_back(fs);
    for (std::size_t k = 0; k < fac.shapes.size(); ++k) {
      bodies += fac.counts[k];
      spheres += fac.counts[k] * model.shapes[fac.shapes[k]].radii.size();
    }
  }
  reserve_state(s, bodies, spheres);
}

bool factories_finished(const State& s) {
  for (const auto& f : s.factories)
    if (!f.finished) return false;
  return true;
}

std::int64_t run_factories(const Model& model, State& s) {
  std::int64_t placed_total = 0;
  for (std::size_t f = 0; f < model.factories.size(); ++f) {
    const Factory& fac = model.factories[f];
    FactoryState& fs = s.factories[f];
    if (fs.finished || s.time + 1e-12 < fs.next_time) continue;
    const std::int64_t total = fac.total();
    // in double first: a rate so high that rate x time passes what an int64 holds means "all"
    const double wanted = fac.rate * (s.time - fac.start + fac.insert_every);
    const std::int64_t due = fac.once || !(wanted < double(total)) ? total : std::llround(wanted);
    fs.next_time += fac.insert_every;
    if (due <= fs.inserted) continue;
    // hash the live spheres around the region
    double rmax = 0;
    for (int sh : fac.shapes)
      for (double r : model.shapes[sh].radii) rmax = std::max(rmax, r);
    for (std::size_t i = 0; i < s.n_spheres(); ++i) rmax = std::max(rmax, s.sphere_radius[i]);
    SphereHash hash{2 * rmax, {}};
    Vec3 lo, hi;
    fac.region.bounds(lo, hi);
    lo -= Vec3::Constant(2 * rmax), hi += Vec3::Constant(2 * rmax);
    for (std::size_t i = 0; i < s.n_spheres(); ++i) {
      const Vec3& p = s.sphere_position[i];
      if (s.alive[s.sphere_body[i]] && (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
        hash.add(p, s.sphere_radius[i]);
    }
    Xoshiro g{fs.rng_state};
    std::vector<Vec3> world;
    bool region_full = false;
    while (fs.inserted < due && !region_full) {
      // the next body's shape, in proportion to what remains
      std::int64_t left = 0;
      for (auto c : fs.remaining) left += c;
      std::int64_t pick = std::int64_t(g.uniform() * double(left));
      std::size_t k = 0;
      while (pick >= fs.remaining[k]) pick -= fs.remaining[k++];
      const Shape& shape = model.shapes[fac.shapes[k]];
      bool placed = false;
      for (int attempt = 0; attempt < fac.max_attempts && !placed; ++attempt) {
        InitialBody b;
        b.shape = fac.shapes[k];
        b.velocity = fac.velocity;
        b.orientation = fac.random_orientation ? random_rotation(g) : Quat::Identity();
        if (!random_centre(fac.region, shape.bounding_radius, g, b.position)) break;
        const Eigen::Matrix3d rot = b.orientation.toRotationMatrix();
        world.clear();
        bool clear = true;
        for (std::size_t q = 0; q < shape.radii.size() && clear; ++q) {
          world.push_back(b.position + rot * shape.offsets[q]);
          clear = !hash.overlaps(world.back(), shape.radii[q]);
        }
        if (!clear) continue;
        add_body(model, s, b, s.next_body_id++);
        for (std::size_t q = 0; q < shape.radii.size(); ++q) hash.add(world[q], shape.radii[q]);
        placed = true;
      }
      if (!placed) {
        region_full = true;
        break;
      }
      --fs.remaining[k];
      ++fs.inserted;
      ++placed_total;
      fs.last_placement = s.time;
    }
    if (fs.inserted >= total) fs.finished = true;
    if (!fs.finished) {
      std::ostringstream m;
      if (fac.once) {
        m << "factory " << f + 1 << " placed only " << fs.inserted << " of its " << total
          << " bodies without overlaps: its region is too small (or the bodies too large) for them";
        throw core::RunError(m.str());
      }
      if (s.time - fs.last_placement > fac.give_up_after) {
        m << "factory " << f + 1 << " could not place a body for " << s.time - fs.last_placement << " s at t = " << s.time
          << " s (" << fs.inserted << " of " << total
          << " inserted): its region stays full, so the outflow is blocked or the rate too high";
        throw core::RunError(m.str());
      }
    }
  }
  return placed_total;
}

}  // namespace dem
