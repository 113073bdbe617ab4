#include "dem/neighbours.hpp"

#include "dem/mesh_contacts.hpp"
#include "dem/row_blocks.hpp"
#include "dem/team.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <omp.h>
#include <type_traits>

namespace dem {
namespace {

struct Grid {
  Vec3 origin;
  double cell = 0;
  int nx = 1, ny = 1, nz = 1;
  // clamped before the cast: a sphere far outside the domain (about to be removed as lost)
  // would overflow the int, and a NaN (a run blowing up, refused after the step) is cell 0
  static int along(double offset, double cell, int n) {
    const double c = offset / cell;
    return c > 0 ? int(std::min(c, double(n - 1))) : 0;
  }
  std::array<int, 3> coords(const Vec3& p) const {
    return {along(p.x() - origin.x(), cell, nx), along(p.y() - origin.y(), cell, ny), along(p.z() - origin.z(), cell, nz)};
  }
};

// cells of at least `cell` over the box from origin of `size`
Grid grid_over(const Vec3& origin, const Vec3& size, double cell) {
  Grid g;
  g.origin = origin;
  g.cell = cell;
  // keep the grid to at most ~8M cells; a coarser grid is slower but still correct
  while ((size / g.cell).prod() > 8e6) g.cell *= 1.25;
  g.nx = std::max(1, int(std::ceil(size.x() / g.cell)));
  g.ny = std::max(1, int(std::ceil(size.y() / g.cell)));
  g.nz = std::max(1, int(std::ceil(size.z() / g.cell)));
  return g;
}

Grid make_grid(const Model& model, const State& s) {
  double rmax = 0;
  for (std::size_t i = 0; i < s.n_spheres(); ++i) rmax = std::max(rmax, s.sphere_radius[i]);
  return grid_over(model.domain_min, model.domain_max - model.domain_min, 2 * rmax + model.skin);
}

// f(i) for every sphere i on threads_for(n) threads, in chunks handed out in turn; each i
// writes only its own slots, so the result is the same for any count.
template <class F>
void team_for(std::size_t n, F&& f) {
  Team::shared().parallel_for(threads_for(n), std::int64_t(n), 256, std::forward<F>(f));
}

// Runs each task once on the team, as many at a time as it has threads (tasks that write
// disjoint data, such as one array reordered each).
void each_on_team(int threads, std::initializer_list<std::function<void()>> tasks) {
  const std::function<void()>* const task = tasks.begin();
  Team::shared().parallel_for(threads, std::int64_t(tasks.size()), 1, [&](std::int64_t k) { task[k](); });
}

}  // namespace

int threads_for(std::size_t n) { return n > kParallelMin ? omp_get_max_threads() : 1; }

bool list_is_current(const Model& model, const State& s) {
  const auto& nl = s.neighbours;
  return nl.position_at_build.size() == s.n_spheres() && nl.start.size() == s.n_spheres() + 1 &&
         (!model.per_sphere_skin() || nl.half_skin.size() == s.n_spheres());
}

bool needs_rebuild(const Model& model, const State& s) {
  if (!list_is_current(model, s)) return true;
  const auto& nl = s.neighbours;
  const bool per_sphere = model.per_sphere_skin();
  const double limit2 = 0.25 * model.skin * model.skin;
  std::atomic<bool> rebuild{false};
  team_for(s.n_spheres(), [&](std::int64_t i) {
    const double h = per_sphere ? nl.half_skin[i] : 0;
    if (s.alive[s.sphere_body[i]] && (s.sphere_position[i] - nl.position_at_build[i]).squaredNorm() > (per_sphere ? h * h : limit2))
      rebuild.store(true, std::memory_order_relaxed);
  });
  return rebuild.load();
}

namespace {

// Reorders v by old_of_new through a scratch buffer that is swapped in: after the first
// reorder the buffers only trade places, so later rebuilds allocate nothing.
template <class T>
void permute(std::vector<T>& v, const std::vector<std::int32_t>& old_of_new) {
  thread_local std::vector<T> scratch;
  scratch.resize(v.size());
  for (std::size_t k = 0; k < old_of_new.size(); ++k) scratch[k] = v[old_of_new[k]];
  v.swap(scratch);
}

// Puts bodies (and so their spheres) in cell order, dead ones last, so each thread's share
// of the loops is a compact block of space and neighbours sit close in memory. Fills
// nl.old_sphere (new sphere -> old index) for the history merge; empty if nothing moved.
// Returns the grid axes from the slowest to the fastest of the order.
std::array<int, 3> sort_bodies_by_cell(State& s, const Grid& g, std::size_t walls, bool meshes) {
  auto& nl = s.neighbours;
  nl.old_sphere.clear();
  const std::size_t nb = s.n_bodies();
  // (kept from build to build; referenced, not named, in the team's tasks, which run on
  // threads with thread_locals of their own)
  thread_local std::vector<std::int64_t> kept_key;
  thread_local std::vector<std::int32_t> kept_order, first;
  std::vector<std::int64_t>& key = kept_key;
  std::vector<std::int32_t>& order = kept_order;
  // cells slowest along the bodies' longest extent: the threads' shares (contiguous runs of
  // this order) are then slabs across it, whose boundaries with each other are small, and a
  // sphere's partners in the next slab lie the fewest indices away. The extent is the span
  // of the middle 90 % of the bodies along each axis: a heap's sparse stream, taller than the
  // bed is wide, would otherwise make the height the slowest axis, and every bed sphere's
  // partners a whole layer of the bed away in memory.
  Vec3 extent = Vec3::Zero();
  const int nt = threads_for(nb);
  Team::shared().parallel_for(nt, 3, 1, [&](std::int64_t a) {  // an axis a task
    thread_local std::vector<double> kept_along;
    std::vector<double>& along = kept_along;
    along.clear();
    for (std::size_t b = 0; b < nb; ++b)
      if (s.alive[b]) along.push_back(s.position[b][a]);
    if (along.empty()) return;
    const std::size_t k0 = along.size() / 20, k1 = along.size() - 1 - along.size() / 20;
    std::nth_element(along.begin(), along.begin() + std::ptrdiff_t(k0), along.end());
    const double lo = along[k0];
    std::nth_element(along.begin(), along.begin() + std::ptrdiff_t(k1), along.end());
    extent[a] = along[k1] - lo;
  });
  std::array<int, 3> axis{0, 1, 2};
  std::stable_sort(axis.begin(), axis.end(), [&](int a, int b) { return extent[a] > extent[b]; });
  const std::array<int, 3> cells{g.nx, g.ny, g.nz};
  key.resize(nb);
  team_for(nb, [&](std::int64_t b) {
    if (!s.alive[b]) {
      key[b] = std::int64_t(1) << 40;
      return;
    }
    const auto c = g.coords(s.position[b]);
    key[b] = (std::int64_t(c[axis[0]]) * cells[axis[1]] + c[axis[1]]) * cells[axis[2]] + c[axis[2]];
  });
  order.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) order[b] = std::int32_t(b);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return key[a] < key[b]; });
  bool identity = true;
  for (std::size_t b = 0; b < nb && identity; ++b) identity = order[b] == std::int32_t(b);
  if (identity) return axis;
  // spheres follow their bodies
  std::vector<std::int32_t>& old_sphere = nl.old_sphere;  // stays filled for the history merge
  for (std::int32_t b : order)
    for (std::int32_t i = s.first_sphere[b]; i < s.first_sphere[b + 1]; ++i) old_sphere.push_back(i);
  // the arrays reordered an array a task on the team (each task writes its own array only)
  each_on_team(nt, {[&] { permute(s.body_id, order); }, [&] { permute(s.body_shape, order); },
                    [&] { permute(s.alive, order); }, [&] { permute(s.position, order); },
                    [&] { permute(s.velocity, order); }, [&] { permute(s.orientation, order); },
                    [&] { permute(s.angular_momentum, order); }, [&] { permute(s.angular_velocity, order); },
                    [&] { permute(s.force, order); }, [&] { permute(s.torque, order); },
                    [&] { permute(s.body_mass, order); }, [&] { permute(s.body_inertia_min, order); }});
  first.assign(nb + 1, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    const std::int32_t b = order[k];
    first[k + 1] = first[k] + (s.first_sphere[b + 1] - s.first_sphere[b]);
  }
  s.first_sphere.swap(first);
  for (std::size_t k = 0; k < nb; ++k)
    for (std::int32_t i = s.first_sphere[k]; i < s.first_sphere[k + 1]; ++i) s.sphere_body[i] = std::int32_t(k);
  // per-sphere contact memory with walls and meshes moves with its sphere
  auto permute_rows = [&](auto& v, std::size_t width) {
    if (width == 0 || v.size() != old_sphere.size() * width) return;
    thread_local std::remove_reference_t<decltype(v)> out;
    out.resize(v.size());
    for (std::size_t k = 0; k < old_sphere.size(); ++k)
      for (std::size_t w = 0; w < width; ++w) out[k * width + w] = v[std::size_t(old_sphere[k]) * width + w];
    v.swap(out);
  };
  each_on_team(nt, {[&] { permute(s.sphere_index, old_sphere); }, [&] { permute(s.sphere_radius, old_sphere); },
                    [&] { permute(s.sphere_material, old_sphere); }, [&] { permute(s.sphere_position, old_sphere); },
                    [&] { permute(s.sphere_force, old_sphere); }, [&] { permute(s.sphere_torque, old_sphere); },
                    [&] { permute_rows(nl.wall_history.tangential, walls); },
                    [&] { permute_rows(nl.wall_history.rolling, walls); },
                    [&] { if (meshes) permute_rows(nl.mesh_slot_key, kMeshSlots); },
                    [&] { if (meshes) permute_rows(nl.mesh_slot_history, kMeshSlots); }});
  return axis;
}

// Indices i with cell[i] >= 0 binned by cell into `item`, in index order within a cell. Only
// occupied cells are touched: range[c] holds cell c's run of `item` while its stamp is the
// returned one, so an empty cell is never cleared, written or read back (a heap's domain is
// mostly empty: a stream above a bed).
std::uint32_t bin_by_cell(const std::vector<std::int32_t>& cell, std::size_t cells, std::vector<NeighbourList::CellRange>& range,
                          std::uint32_t& last_stamp, std::vector<std::int32_t>& occupied, std::vector<std::int32_t>& item) {
  if (range.size() != cells || last_stamp == std::numeric_limits<std::uint32_t>::max()) {
    range.assign(cells, {});
    last_stamp = 0;
  }
  const std::uint32_t stamp = ++last_stamp;
  NeighbourList::CellRange* const r = range.data();
  occupied.clear();
  for (const std::int32_t c : cell) {
    if (c < 0) continue;
    if (r[c].stamp != stamp) r[c] = {stamp, 0, 0}, occupied.push_back(c);
    ++r[c].count;
  }
  std::int32_t placed = 0;
  for (const std::int32_t c : occupied) r[c].first = placed, placed += r[c].count, r[c].count = 0;
  item.resize(std::size_t(placed));
  for (std::size_t i = 0; i < cell.size(); ++i)
    if (const std::int32_t c = cell[i]; c >= 0) item[std::size_t(r[c].first + r[c].count++)] = std::int32_t(i);
  return stamp;
}

// A bounding sphere's reach, a hair wider for the rounding of the spheres' positions from
// their body's: a pair it keeps that does not reach is only tested again.
constexpr double kBoundWider = 1 + 1e-9;

// Each live body's partners b > a whose bounding spheres come within the skin of each other
// (nl.body_start / nl.body_partner, a CSR list in body order), from a grid of cells as wide
// as the widest two bodies' reach, each cell's bodies in ascending order. A clump's spheres
// sit within its bounding sphere, so every sphere pair of a listed body pair that can be
// within reach of each other is between two of these bodies.
void find_body_partners(const Model& model, const State& s, const Grid& g, NeighbourList& nl) {
  const auto nb = static_cast<std::int32_t>(s.n_bodies());
  nl.body_reach.resize(std::size_t(nb));
  double rmax = 0;
  for (std::int32_t b = 0; b < nb; ++b) {
    nl.body_reach[b] = model.shapes[std::size_t(s.body_shape[b])].bounding_radius;
    if (s.alive[b]) rmax = std::max(rmax, nl.body_reach[b]);
  }
  const Grid G = grid_over(g.origin, g.cell * Vec3(g.nx, g.ny, g.nz), 2 * rmax + model.skin);
  std::vector<std::int32_t>& cell = nl.body_cell;
  cell.resize(std::size_t(nb));
  auto cell_of = [&](const std::array<int, 3>& e) { return (e[0] * G.ny + e[1]) * G.nz + e[2]; };
  team_for(std::size_t(nb), [&](std::int64_t b) { cell[b] = s.alive[b] ? cell_of(G.coords(s.position[b])) : -1; });
  const std::uint32_t stamp = bin_by_cell(cell, std::size_t(G.nx) * G.ny * G.nz, nl.body_cell_range, nl.body_cell_stamp,
                                          nl.body_occupied_cells, nl.body_cell_body);
  const NeighbourList::CellRange* const range = nl.body_cell_range.data();
  const std::int32_t* const in_cell = nl.body_cell_body.data();
  const Vec3* const centre = s.position.data();
  const double* const bound = nl.body_reach.data();
  const double skin = model.skin;
  find_rows(threads_for(std::size_t(nb)), nb, nl.body_blocks, nl.body_start, [&](std::int64_t a, auto&& push) {
    const int c = cell[a];
    if (c < 0) return;
    const int u = c / (G.ny * G.nz), v = (c / G.nz) % G.ny, w = c % G.nz;
    const Vec3 p = centre[a];
    const double ra = bound[a] + skin;
    for (int du = -1; du <= 1; ++du)
      for (int dv = -1; dv <= 1; ++dv)
        for (int dw = -1; dw <= 1; ++dw) {
          const int x = u + du, y = v + dv, z = w + dw;
          if (x < 0 || y < 0 || z < 0 || x >= G.nx || y >= G.ny || z >= G.nz) continue;
          const NeighbourList::CellRange& r = range[(x * G.ny + y) * G.nz + z];
          if (r.stamp != stamp) continue;  // empty
          for (std::int32_t q = r.first + r.count - 1; q >= r.first; --q) {
            const std::int32_t b = in_cell[q];
            if (b <= a) break;
            const double reach = (ra + bound[b]) * kBoundWider;
            push.keep(b, (centre[b] - p).squaredNorm() < reach * reach);
          }
        }
  });
  nl.body_partner.resize(std::size_t(nl.body_start[std::size_t(nb)]));
  place_rows(threads_for(std::size_t(nb)), nb, nl.body_blocks, nl.body_start, nl.body_partner, [](std::int64_t) {});
}

}  // namespace

void note_touching_ends(NeighbourList& nl) {
  const std::size_t n = nl.start.empty() ? 0 : nl.start.size() - 1;
  nl.touching_end.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t p = nl.start[i];
    while (p < nl.start[i + 1] && nl.touching[std::size_t(p)]) ++p;
    nl.touching_end[i] = p;
  }
}

void rebuild_neighbours(const Model& model, State& s) {
  auto& nl = s.neighbours;
  const auto n = static_cast<std::int32_t>(s.n_spheres());
  const Grid g = make_grid(model, s);
  // per-sphere wall and mesh memory sized for every sphere (new ones start empty)
  const std::size_t walls = model.planes.size() + model.rects.size();
  const bool rolling = keeps_rolling_history(model.pair_laws);
  nl.wall_history.resize(std::size_t(n) * walls, rolling);
  const bool meshes = !model.mesh_triangles.empty();
  if (meshes) {
    nl.mesh_slot_key.resize(std::size_t(n) * kMeshSlots, -1);
    nl.mesh_slot_history.resize(std::size_t(n) * kMeshSlots);
  }
  const std::array<int, 3> axis = sort_bodies_by_cell(s, g, walls, meshes);
  const std::size_t cells = std::size_t(g.nx) * g.ny * g.nz;
  // each sphere's half skin from its speed now (its centre's, spin included); the grid's
  // cells are sized for the widest, so the search below finds every pair either way
  const bool per_sphere = model.per_sphere_skin();
  if (per_sphere) {
    nl.half_skin.resize(std::size_t(n));
    const double lo = 0.5 * model.skin_min, hi = 0.5 * model.skin, span = model.time_step * model.skin_steps;
    team_for(std::size_t(n), [&](std::int64_t i) {
      const std::int32_t b = s.sphere_body[i];
      const Vec3 v = s.velocity[b] + s.angular_velocity[b].cross(s.sphere_position[i] - s.position[b]);
      const double h = v.norm() * span;
      nl.half_skin[i] = !(h <= hi) ? hi : std::max(h, lo);  // (a NaN speed: the widest)
    });
  } else {
    nl.half_skin.clear();
  }
  // a pair's gap may be up to the skin for it to be listed, or with per-sphere skins the
  // two spheres' half skins (each moves at most its half skin before the next build)
  const double* const half_skin = nl.half_skin.data();

  // Cells are numbered in the sort's axis order (u slowest, w fastest), so the spheres,
  // sorted by the same key, visit the cell table in ascending order.
  const std::array<int, 3> extent{g.nx, g.ny, g.nz};
  const int nu = extent[axis[0]], nv = extent[axis[1]], nw = extent[axis[2]];
  auto cell_of = [&](const Vec3& p) {
    const std::array<int, 3> e = g.coords(p);
    return (e[axis[0]] * nv + e[axis[1]]) * nw + e[axis[2]];
  };

  // Every body a single sphere, each sphere's cell no lower than the one before and dead
  // spheres only after the live ones (a ball's sphere sits at its body's centre, so sorted
  // balls always are): a cell's spheres are then one run of indices, and so are three cells
  // in a row along w.
  bool in_runs = s.n_spheres() == s.n_bodies();
  if (in_runs) {
    nl.sphere_cell.resize(n);
    team_for(std::size_t(n), [&](std::int64_t i) { nl.sphere_cell[i] = s.alive[s.sphere_body[i]] ? cell_of(s.sphere_position[i]) : -1; });
    bool dead_seen = false;
    for (std::int32_t i = 0, last = -1; i < n && in_runs; ++i) {
      const int c = nl.sphere_cell[i];
      if (c < 0) {
        dead_seen = true;
        continue;
      }
      in_runs = !dead_seen && last <= c;
      last = c;
    }
  }
  std::uint32_t stamp = 0;
  if (in_runs) {
    // the live spheres by cell, in sphere order within a cell
    stamp = bin_by_cell(nl.sphere_cell, cells, nl.cell_range, nl.cell_stamp, nl.occupied_cells, nl.cell_sphere);
  } else {
    // Bodies not all single spheres (or balls out of cell order): candidates from the body
    // pairs whose bounding spheres come within the skin. A clump's spheres overlap by half,
    // so a cell held a dozen sphere centres, and the 27 cells around a sphere ~160
    // candidates for its ~5 partners; its partner bodies hold a few dozen.
    find_body_partners(model, s, g, nl);
  }
  const NeighbourList::CellRange* const range = nl.cell_range.data();
  const Vec3* const position = s.sphere_position.data();
  const double* const radius = s.sphere_radius.data();
  // the candidates j in [lo, hi) of a sphere at p of radius ri (half skin h_i with per-sphere
  // skins) within ri + r_j + skin (or ri + r_j + h_i + h_j) of it, handed to emit: one test,
  // in the same operations, for both searches below, so their lists are the same to the bit
  auto scan_run = [&](const Vec3& p, double ri, double h_i, std::int32_t lo, std::int32_t hi, auto&& emit) {
    if (per_sphere) {
      emit.run(lo, hi, [&](std::int32_t j) {
        const double reach = ri + radius[j] + (h_i + half_skin[j]);
        return (position[j] - p).squaredNorm() < reach * reach;
      });
      return;
    }
    const double skin = model.skin;
    emit.run(lo, hi, [&](std::int32_t j) {
      const double reach = ri + radius[j] + skin;
      return (position[j] - p).squaredNorm() < reach * reach;
    });
  };
  // candidate partners j > i within r_i + r_j + skin, other bodies only: the spheres of the
  // bodies b > i's body listed with it whose bounding sphere i comes within reach of, each
  // body's spheres one run for scan_run. A body's spheres follow it in index order, so every
  // sphere of a later body has a higher index.
  auto for_each_partner = [&](std::int32_t i, auto&& emit) {
    const std::int32_t a = s.sphere_body[i];
    if (!s.alive[a]) return;
    const Vec3 p = position[i];
    const double ri = radius[i], h_i = per_sphere ? half_skin[i] : 0.0, skin = model.skin;
    const double to_bound = ri + skin;
    for (std::int32_t q = nl.body_start[a]; q < nl.body_start[a + 1]; ++q) {
      const std::int32_t b = nl.body_partner[std::size_t(q)];
      const double bound = (to_bound + nl.body_reach[b]) * kBoundWider;
      if ((s.position[b] - p).squaredNorm() >= bound * bound) continue;
      scan_run(p, ri, h_i, s.first_sphere[b], s.first_sphere[b + 1], emit);
    }
  };
  // The same in runs (in_runs): the partners j > i lie in five runs of indices, the rest of
  // i's own row and the four rows after it, found with no per-candidate index lookup or
  // same-body test; rows are put in one order when they are placed, so the list is the same.
  // the run of sphere indices [lo, hi) of cells w0..w1 of row (u, v)
  auto run_of = [&](int u, int v, int w0, int w1) {
    std::int32_t lo = 0, hi = 0;
    bool any = false;
    const NeighbourList::CellRange* const row = range + (u * nv + v) * nw;
    for (int w = w0; w <= w1; ++w) {
      const NeighbourList::CellRange& r = row[w];
      if (r.stamp != stamp) continue;
      const std::int32_t first = nl.cell_sphere[std::size_t(r.first)];
      if (!any) lo = first, any = true;
      hi = first + r.count;
    }
    return std::pair{lo, hi};
  };
  auto for_each_partner_in_runs = [&](std::int32_t i, auto&& emit) {
    const int c = nl.sphere_cell[i];
    if (c < 0) return;
    const int u = c / (nv * nw), v = (c / nw) % nv, w = c % nw;
    const Vec3 p = position[i];
    const double ri = radius[i], h_i = per_sphere ? half_skin[i] : 0.0;
    auto scan = [&](std::int32_t lo, std::int32_t hi) { scan_run(p, ri, h_i, lo, hi, emit); };
    const int w0 = std::max(w - 1, 0), w1 = std::min(w + 1, nw - 1);
    scan(i + 1, run_of(u, v, w, w1).second);
    if (v + 1 < nv) {
      const auto [lo, hi] = run_of(u, v + 1, w0, w1);
      scan(lo, hi);
    }
    if (u + 1 < nu)
      for (int dv = -1; dv <= 1; ++dv)
        if (v + dv >= 0 && v + dv < nv) {
          const auto [lo, hi] = run_of(u + 1, v + dv, w0, w1);
          scan(lo, hi);
        }
  };
  std::vector<std::int32_t>& count = nl.next_start;
  if (in_runs)
    find_rows(threads_for(std::size_t(n)), n, nl.row_blocks, count, [&](std::int64_t i, auto&& push) {
      for_each_partner_in_runs(std::int32_t(i), push);
    });
  else
    find_rows(threads_for(std::size_t(n)), n, nl.row_blocks, count, [&](std::int64_t i, auto&& push) {
      for_each_partner(std::int32_t(i), push);
    });
  std::vector<std::int32_t>& partner = nl.next_partner;
  HistoryColumns& history = nl.next_history;
  std::vector<char>& touching = nl.next_touching;
  partner.resize(count[n]);
  // (sized only: each row is cleared where it is placed, on the team)
  history.resize(count[n], rolling);
  touching.resize(count[n]);
  auto place = [&](std::int32_t i) {
    std::sort(partner.begin() + count[i], partner.begin() + count[i + 1]);
    std::fill(history.tangential.begin() + count[i], history.tangential.begin() + count[i + 1], Vec3::Zero());
    if (rolling) std::fill(history.rolling.begin() + count[i], history.rolling.begin() + count[i + 1], Vec3::Zero());
    std::fill(touching.begin() + count[i], touching.begin() + count[i + 1], char(0));
    // carry over the history of pairs that were already listed; after a reorder, look the
    // pair up by its old indices (stored at the smaller one, so a swap flips the sign of
    // the history vectors, which are i's view of the contact) in its old row (a few pairs,
    // in the order below: searched through, not bisected)
    const std::int32_t old_n = std::int32_t(nl.start.size()) - 1;
    for (std::int32_t p = count[i]; p < count[i + 1]; ++p) {
      std::int32_t oi = i, oj = partner[p];
      if (!nl.old_sphere.empty()) oi = nl.old_sphere[oi], oj = nl.old_sphere[oj];
      const bool swapped = oi > oj;
      if (swapped) std::swap(oi, oj);
      if (oi >= old_n) continue;  // a sphere new since the last build
      const auto first = nl.partner.begin() + nl.start[oi], last = nl.partner.begin() + nl.start[oi + 1];
      const auto it = std::find(first, last, oj);
      if (it == last) continue;
      const std::size_t o = std::size_t(it - nl.partner.begin());
      const double sign = swapped ? -1.0 : 1.0;
      history.tangential[p] = sign * nl.history.tangential[o];
      if (rolling) history.rolling[p] = sign * nl.history.rolling[o];
      touching[p] = nl.touching[o];
    }
    // then the pairs touching now first, each group in partner order (a stable partition).
    // In a bed, touching and apart pairs alternate at random along a row, and the pair loop's
    // test of each (step.cpp) went the unpredicted way about every other pair; in a state
    // beyond the cache each such miss also throws away the loads in flight for the pairs
    // after it. Contacts last many steps, so the test now falls the same way along runs.
    std::int32_t w = count[i];
    for (std::int32_t p = w; p < count[i + 1]; ++p) {
      if (!touching[p]) continue;
      if (p != w) {  // the touching pair moves up to w, the apart ones between shift by one
        const auto up = [w, p](auto& column) { std::rotate(column.begin() + w, column.begin() + p, column.begin() + p + 1); };
        up(partner);
        up(history.tangential);
        if (rolling) up(history.rolling);
        up(touching);
      }
      ++w;
    }
    nl.touching_end[std::size_t(i)] = w;
  };
  nl.touching_end.resize(std::size_t(n));
  place_rows(threads_for(std::size_t(n)), n, nl.row_blocks, count, partner, [&](std::int64_t i) { place(std::int32_t(i)); });
  nl.start.swap(count);
  nl.partner.swap(partner);
  nl.history.swap(history);
  nl.touching.swap(touching);
  const std::size_t pairs = nl.partner.size();
  nl.force.resize(pairs);
  nl.torque_j.resize(pairs);

  // reverse lists: for sphere j, the pairs in which it is the partner (in pair order); the
  // pair loop adds the first sphere's share directly
  nl.gather_start.assign(n + 1, 0);
  for (std::size_t p = 0; p < pairs; ++p) ++nl.gather_start[nl.partner[p] + 1];
  for (std::int32_t i = 0; i < n; ++i) nl.gather_start[i + 1] += nl.gather_start[i];
  nl.gather.resize(nl.gather_start[n]);
  nl.fill.assign(nl.gather_start.begin(), nl.gather_start.end() - 1);
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t p = nl.start[i]; p < nl.start[i + 1]; ++p) nl.gather[nl.fill[nl.partner[p]]++] = p;

  build_mesh_candidates(model, s, g.origin, g.cell, g.nx, g.ny, g.nz);
  // the positions the list was built at, and the walls a sphere can reach before the next
  // build (it moves at most half the skin)
  nl.position_at_build.resize(n);
  nl.wall_mask.resize(n);
  team_for(std::size_t(n), [&](std::int64_t i) {
    nl.position_at_build[i] = s.sphere_position[i];
    std::uint64_t mask = 0;
    const Vec3& p = s.sphere_position[i];
    const double reach = s.sphere_radius[i] + model.skin;
    for (std::size_t w = 0; w < walls; ++w) {
      double d;
      if (w < model.planes.size()) {
        d = std::abs((p - model.planes[w].point).dot(model.planes[w].normal));
      } else {
        d = gap_to(model.rects[w - model.planes.size()], p).distance;
      }
      if (d < reach || w >= 64) mask |= std::uint64_t(1) << std::min<std::size_t>(w, 63);
    }
    nl.wall_mask[i] = mask;
  });
  ++nl.builds;
}

void ensure_shares(State& s, int threads) {
  auto& nl = s.neighbours;
  if (nl.shares_at_build == nl.builds && nl.share_body.size() == std::size_t(threads) + 1) {
    // no rebuild (a settled bed goes thousands of steps without one): rebalance anyway once
    // the threads have a tenth of a second of work on record and it is uneven by over 2 %
    const auto [lo, hi] = std::minmax_element(nl.share_seconds.begin(), nl.share_seconds.end());
    if (nl.share_seconds.empty() || *hi < 0.1 || *lo > 0.98 * *hi) return;
  }
  const auto nb = static_cast<std::int32_t>(s.n_bodies());
  const bool listed = nl.start.size() == s.n_spheres() + 1 && nl.touching.size() == nl.partner.size() &&
                      nl.wall_mask.size() == s.n_spheres();
  // cost of a sphere, in units of a listed pair's distance check (~5 ns; fitted to per-thread
  // timings of the bench pours): its own drift, gather and kick, its listed pairs, a touching
  // pair's force law, and the walls within reach. Each body's cost, and each sphere's
  // furthest partner body, in one pass over the list on the team (a heap rebuilds every ~20
  // steps, and three serial passes over its pairs here took ~3 % of its run on the thread
  // the other waited for); everything after it reads these in body order, as before.
  std::vector<double>& body_cost = nl.share_body_cost;
  std::vector<std::int32_t>& far_partner = nl.share_far_partner;  // per sphere; -1: no partner
  body_cost.resize(std::size_t(nb));
  far_partner.resize(s.n_spheres());
  team_for(std::size_t(nb), [&](std::int64_t b) {
    const bool alive = s.alive[b] != 0;  // (a dead body costs nothing, but its spheres get a far partner)
    double c = 0;
    for (std::int32_t i = s.first_sphere[b]; i < s.first_sphere[b + 1]; ++i) {
      std::int32_t far = -1;
      if (alive) c += 20;
      if (listed) {
        for (std::int32_t p = nl.start[i]; p < nl.start[i + 1]; ++p) {
          if (alive) c += nl.touching[p] ? 9 : 1;
          far = std::max(far, s.sphere_body[nl.partner[p]]);
        }
        if (alive) c += __builtin_popcountll(nl.wall_mask[i]);
      }
      far_partner[std::size_t(i)] = far;
    }
    body_cost[std::size_t(b)] = c;
  });
  // each share's fraction of the cost: equal at first, then in proportion to the speed its
  // thread showed (fraction per second), half way from the old fractions to damp the noise
  std::vector<double>& fraction = nl.share_fraction;
  const bool measured = fraction.size() == std::size_t(threads) && nl.share_seconds.size() == std::size_t(threads) &&
                        *std::min_element(nl.share_seconds.begin(), nl.share_seconds.end()) > 0;
  if (measured) {
    double sum = 0;
    std::vector<double> speed(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) sum += speed[t] = fraction[t] / nl.share_seconds[t];
    for (int t = 0; t < threads; ++t) fraction[t] = std::max(0.5 * fraction[t] + 0.5 * speed[t] / sum, 0.1 / threads);
  } else if (fraction.size() != std::size_t(threads)) {
    fraction.assign(std::size_t(threads), 1.0 / threads);
  }
  nl.share_seconds.assign(std::size_t(threads), 0.0);
  double total = 0, sum_fraction = 0;
  for (std::int32_t b = 0; b < nb; ++b) total += body_cost[std::size_t(b)];
  for (double f : fraction) sum_fraction += f;
  nl.share_body.assign(std::size_t(threads) + 1, nb);
  nl.share_body[0] = 0;
  double done = 0, target = total * fraction[0] / sum_fraction;
  int t = 1;
  for (std::int32_t b = 0; b < nb && t < threads; ++b) {
    while (t < threads && done >= target) {
      nl.share_body[t] = b;
      target += total * fraction[t++] / sum_fraction;
    }
    done += body_cost[std::size_t(b)];
  }
  // the boundary of share t: up to the last of its spheres that a sphere of an earlier share
  // lists as a partner (partners j > i, so only later shares have a boundary)
  nl.share_inner_body.assign(nl.share_body.begin(), nl.share_body.end() - 1);
  // the first sphere of each share with a partner in a later one (none: the share's end)
  nl.share_cross_sphere.resize(std::size_t(threads));
  for (int t = 0; t < threads; ++t) nl.share_cross_sphere[t] = s.first_sphere[nl.share_body[t + 1]];
  if (listed) {
    std::vector<std::int32_t> last_partner(std::size_t(threads), -1);
    int owner = 0;
    for (std::int32_t b = 0; b < nb; ++b) {
      while (owner + 1 < threads && b >= nl.share_body[owner + 1]) ++owner;
      const std::int32_t own_end = nl.share_body[owner + 1];
      for (std::int32_t i = s.first_sphere[b]; i < s.first_sphere[b + 1]; ++i) {
        if (far_partner[std::size_t(i)] < own_end) continue;  // every partner in its own share
        for (std::int32_t p = nl.start[i]; p < nl.start[i + 1]; ++p) {
          const std::int32_t j = nl.partner[p];
          const std::int32_t bj = s.sphere_body[j];
          if (bj < own_end) continue;  // own share
          const int t = int(std::upper_bound(nl.share_body.begin(), nl.share_body.end() - 1, bj) - nl.share_body.begin()) - 1;
          last_partner[t] = std::max(last_partner[t], bj);
          nl.share_cross_sphere[owner] = std::min(nl.share_cross_sphere[owner], i);
        }
      }
    }
    for (int t = 1; t < threads; ++t)
      if (last_partner[t] >= 0) nl.share_inner_body[t] = last_partner[t] + 1;
  }
  // the per-sphere flag the pair loop reads: boundary spheres keep the per-pair slots
  nl.boundary.assign(s.n_spheres(), 0);
  for (int t = 1; t < threads; ++t)
    std::fill(nl.boundary.begin() + s.first_sphere[nl.share_body[t]], nl.boundary.begin() + s.first_sphere[nl.share_inner_body[t]], 1);
  nl.shares_at_build = nl.builds;
}

WorkShare share_of(const State& s, int t, int threads) {
  const auto& shares = s.neighbours.share_body;
  WorkShare w;
  w.index = t;
  w.body_begin = shares[t];
  w.body_end = t + 1 == threads ? std::int64_t(s.n_bodies()) : shares[t + 1];
  w.inner_body = std::min<std::int64_t>(s.neighbours.share_inner_body[t], w.body_end);
  w.sphere_begin = s.first_sphere[w.body_begin];
  w.inner_sphere = s.first_sphere[w.inner_body];
  w.sphere_end = s.first_sphere[w.body_end];
  w.cross_sphere = std::clamp<std::int64_t>(s.neighbours.share_cross_sphere[t], w.sphere_begin, w.sphere_end);
  return w;
}

}  // namespace dem
