#include "dem/mesh_contacts.hpp"

#include <algorithm>
#include <cmath>

#include "dem/contact_law.hpp"
#include "dem/neighbours.hpp"
#include "dem/row_blocks.hpp"
#include "geometry/mesh.hpp"

namespace dem {
namespace {

constexpr int kMaxCandidates = 32;

struct Candidate {
  int triangle;
  int feature;      // 0 face, 1..3 edge, 4..6 vertex
  double overlap;
  Vec3 point;
};

// Whether the point p is farther than d from the plane of triangle t: then so is every point
// of t, and the closest-point search can be skipped. The margin keeps the test from deciding
// a case that the search, rounding otherwise, would decide the other way.
inline bool beyond_plane(const MeshTriangle& t, const Vec3& p, double d) {
  return std::abs((p - t.a).dot(t.normal)) > d * (1 + 1e-9);
}

std::pair<int, int> edge_of(const MeshTriangle& t, int feature) {
  const int k = feature - 1;
  const int a = t.vertex[k], b = t.vertex[(k + 1) % 3];
  return {std::min(a, b), std::max(a, b)};
}

}  // namespace

void build_mesh_candidates(const Model& model, State& s, const Vec3& origin, double cell, int nx, int ny, int nz) {
  auto& nl = s.neighbours;
  const auto n = static_cast<std::int32_t>(s.n_spheres());
  nl.mesh_start.assign(n + 1, 0);
  nl.mesh_candidate.clear();
  if (model.mesh_triangles.empty()) return;
  const std::size_t cells = std::size_t(nx) * ny * nz;
  auto clampi = [](int v, int hi) { return std::clamp(v, 0, hi - 1); };
  if (nl.tri_grid_cell != cell || nl.tri_cell_start.size() != cells + 1) {
    // bin every triangle into the cells whose centre lies within half a cell diagonal plus a
    // cell of it: a sphere reaches at most r + skin <= 2 rmax + skin = cell, so every triangle
    // a sphere in a cell can touch is in that cell's own list (no neighbouring cells to
    // search, no duplicates), and the long slanted facets of a funnel are listed only where
    // they pass, not across their whole bounding box
    nl.tri_grid_cell = cell;
    nl.tri_cell_start.assign(cells + 1, 0);
    const double margin = cell * (std::sqrt(3.0) / 2 + 1);
    std::vector<std::pair<std::int32_t, std::int32_t>> items;  // (cell, triangle), triangles ascending
    for (std::size_t t = 0; t < model.mesh_triangles.size(); ++t) {
      const auto& tr = model.mesh_triangles[t];
      const Vec3 lo = tr.a.cwiseMin(tr.b).cwiseMin(tr.c).array() - margin, hi = tr.a.cwiseMax(tr.b).cwiseMax(tr.c).array() + margin;
      const int i0 = clampi(int((lo.x() - origin.x()) / cell), nx), i1 = clampi(int((hi.x() - origin.x()) / cell), nx);
      const int j0 = clampi(int((lo.y() - origin.y()) / cell), ny), j1 = clampi(int((hi.y() - origin.y()) / cell), ny);
      const int k0 = clampi(int((lo.z() - origin.z()) / cell), nz), k1 = clampi(int((hi.z() - origin.z()) / cell), nz);
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            const Vec3 centre = origin + cell * Vec3(i + 0.5, j + 0.5, k + 0.5);
            if ((geometry::closest_on_triangle(centre, tr.a, tr.b, tr.c).point - centre).squaredNorm() <= margin * margin)
              items.push_back({(k * ny + j) * nx + i, std::int32_t(t)});
          }
    }
    for (const auto& it : items) ++nl.tri_cell_start[it.first + 1];
    for (std::size_t c = 0; c < cells; ++c) nl.tri_cell_start[c + 1] += nl.tri_cell_start[c];
    nl.tri_cell_item.resize(items.size());
    std::vector<std::int32_t> fill(nl.tri_cell_start.begin(), nl.tri_cell_start.end() - 1);
    for (const auto& it : items) nl.tri_cell_item[fill[it.first]++] = it.second;
  }
  // a sphere's candidates: the triangles of its own cell within its reach, in triangle order
  find_rows(threads_for(std::size_t(n)), n, nl.row_blocks, nl.mesh_start, [&](std::int64_t i, auto&& push) {
    if (!s.alive[s.sphere_body[i]]) return;
    const Vec3& p = s.sphere_position[i];
    const double reach = s.sphere_radius[i] + model.skin;
    const int c = (clampi(int((p.z() - origin.z()) / cell), nz) * ny + clampi(int((p.y() - origin.y()) / cell), ny)) * nx +
                  clampi(int((p.x() - origin.x()) / cell), nx);
    for (std::int32_t q = nl.tri_cell_start[c]; q < nl.tri_cell_start[c + 1]; ++q) {
      const auto& tr = model.mesh_triangles[nl.tri_cell_item[q]];
      if (beyond_plane(tr, p, reach)) continue;
      if ((geometry::closest_on_triangle(p, tr.a, tr.b, tr.c).point - p).squaredNorm() <= reach * reach) push(nl.tri_cell_item[q]);
    }
  });
  nl.mesh_candidate.resize(std::size_t(nl.mesh_start[n]));
  // a sphere with no candidate holds no facet's memory until the next build: freed here once,
  // so that the steps can pass it by (add_mesh_contacts)
  const bool slots = nl.mesh_slot_key.size() == std::size_t(n) * kMeshSlots;
  place_rows(threads_for(std::size_t(n)), n, nl.row_blocks, nl.mesh_start, nl.mesh_candidate, [&](std::int64_t i) {
    if (slots && nl.mesh_start[i] == nl.mesh_start[i + 1]) std::fill_n(nl.mesh_slot_key.data() + i * kMeshSlots, kMeshSlots, -1);
  });
  if (nl.mesh_slot_key.size() != std::size_t(n) * kMeshSlots) {
    nl.mesh_slot_key.resize(std::size_t(n) * kMeshSlots, -1);
    nl.mesh_slot_history.resize(std::size_t(n) * kMeshSlots);
  }
}

void add_mesh_contacts(const Model& model, State& s, std::int64_t i, Vec3& f, Vec3& t, double& worst,
                       std::int64_t& worst_sphere, int& contacts) {
  auto& nl = s.neighbours;
  const Vec3& x = s.sphere_position[i];
  const double r = s.sphere_radius[i];
  Candidate cand[kMaxCandidates];
  int nc = 0;
  for (std::int32_t q = nl.mesh_start[i]; q < nl.mesh_start[i + 1] && nc < kMaxCandidates; ++q) {
    const auto& tr = model.mesh_triangles[nl.mesh_candidate[q]];
    if (beyond_plane(tr, x, r)) continue;
    const auto cp = geometry::closest_on_triangle(x, tr.a, tr.b, tr.c);
    const double overlap = r - (x - cp.point).norm();
    if (overlap > 0) cand[nc++] = {nl.mesh_candidate[q], cp.feature, overlap, cp.point};
  }
  std::int32_t* keys = nl.mesh_slot_key.data() + std::size_t(i) * kMeshSlots;
  ContactHistory* hist = nl.mesh_slot_history.data() + std::size_t(i) * kMeshSlots;
  bool slot_used[kMeshSlots] = {};
  if (nc > 0) {
    // faces, then edges, then vertices; deeper first within a class
    std::sort(cand, cand + nc, [](const Candidate& p, const Candidate& q) {
      const int cp = p.feature == 0 ? 0 : p.feature <= 3 ? 1 : 2, cq = q.feature == 0 ? 0 : q.feature <= 3 ? 1 : 2;
      return cp != cq ? cp < cq : p.overlap > q.overlap;
    });
    std::pair<int, int> blocked_edges[3 * kMaxCandidates];
    int blocked_vertices[3 * kMaxCandidates];
    int ne = 0, nv = 0;
    for (int c = 0; c < nc; ++c) {
      const auto& tr = model.mesh_triangles[cand[c].triangle];
      const int feat = cand[c].feature;
      if (feat >= 1 && feat <= 3) {
        const auto e = edge_of(tr, feat);
        if (std::find(blocked_edges, blocked_edges + ne, e) != blocked_edges + ne) continue;
      } else if (feat >= 4) {
        const int v = tr.vertex[feat - 4];
        if (std::find(blocked_vertices, blocked_vertices + nv, v) != blocked_vertices + nv) continue;
      }
      // accepted: block what it covers
      if (feat == 0) {
        for (int k = 0; k < 3; ++k) {
          blocked_edges[ne++] = edge_of(tr, k + 1);
          blocked_vertices[nv++] = tr.vertex[k];
        }
      } else if (feat <= 3) {
        blocked_edges[ne++] = edge_of(tr, feat);
        blocked_vertices[nv++] = tr.vertex[feat - 1];
        blocked_vertices[nv++] = tr.vertex[feat % 3];
      } else {
        blocked_vertices[nv++] = tr.vertex[feat - 4];
      }
      ++contacts;
      if (cand[c].overlap / r > worst) worst = cand[c].overlap / r, worst_sphere = i;
      // history slot keyed by facet: kept while the sphere stays on one flat facet
      int slot = -1;
      for (int k = 0; k < kMeshSlots && slot < 0; ++k)
        if (keys[k] == tr.facet && !slot_used[k]) slot = k;
      for (int k = 0; k < kMeshSlots && slot < 0; ++k)
        if (keys[k] < 0 && !slot_used[k]) slot = k;
      ContactHistory scratch;
      ContactHistory* h = &scratch;
      if (slot >= 0) {
        if (keys[slot] != tr.facet) hist[slot] = ContactHistory{}, keys[slot] = tr.facet;
        slot_used[slot] = true;
        h = &hist[slot];
      }
      const Vec3 d = x - cand[c].point;
      const double dist = d.norm();
      add_wall_contact(model, s, i, dist > 0 ? Vec3(d / dist) : tr.normal, cand[c].overlap, tr.material, *h, f, t);
    }
  }
  // slots not in contact this step are freed
  for (int k = 0; k < kMeshSlots; ++k)
    if (!slot_used[k]) keys[k] = -1;
}

}  // namespace dem
