#include "geometry/mesh.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace geometry {

using Eigen::Vector3d;

ClosestPoint closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5, with the feature recorded
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, 4};
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, 5};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + ab * (d1 / (d1 - d3)), 1};
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, 6};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + ac * (d2 / (d2 - d6)), 3};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), 2};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), 0};
}

void TriangleMesh::finalise() {
  // drop degenerate triangles
  std::vector<std::array<int, 3>> kept;
  for (const auto& t : triangles) {
    const Vector3d n = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    if (n.norm() > 1e-18) kept.push_back(t);
  }
  triangles = kept;
  // merge coincident vertices (STL repeats them per triangle) so edges can be matched
  std::map<std::array<long long, 3>, int> index;
  std::vector<Vector3d> unique;
  double extent = 0;
  for (const auto& v : vertices) extent = std::max(extent, v.cwiseAbs().maxCoeff());
  const double q = std::max(extent, 1e-9) * 1e-9;
  std::vector<int> remap(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const std::array<long long, 3> key = {std::llround(vertices[i].x() / q), std::llround(vertices[i].y() / q),
                                          std::llround(vertices[i].z() / q)};
    auto [it, fresh] = index.emplace(key, int(unique.size()));
    if (fresh) unique.push_back(vertices[i]);
    remap[i] = it->second;
  }
  vertices = unique;
  for (auto& t : triangles)
    for (int& v : t) v = remap[v];

  const std::size_t n = triangles.size();
  normals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = triangles[i];
    normals[i] = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).normalized();
  }
  // edges shared by triangles
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> edges;  // (v_lo, v_hi) -> (triangle, k)
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[i][k], b = triangles[i][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back({int(i), k});
    }
  edge_active.assign(n, {1, 1, 1});
  facet.assign(n, -1);
  std::vector<std::vector<int>> flat_neighbours(n);
  const double coplanar = std::cos(0.5 * M_PI / 180);
  for (const auto& [e, users] : edges) {
    if (users.size() != 2) continue;  // boundary or non-manifold: active
    const auto [t1, k1] = users[0];
    const auto [t2, k2] = users[1];
    if (std::abs(normals[t1].dot(normals[t2])) >= coplanar) {
      edge_active[t1][k1] = edge_active[t2][k2] = 0;
      flat_neighbours[t1].push_back(t2);
      flat_neighbours[t2].push_back(t1);
    }
  }
  // a vertex is active when any edge at it is
  std::vector<char> vertex_flag(vertices.size(), 0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (edge_active[i][k]) vertex_flag[triangles[i][k]] = vertex_flag[triangles[i][(k + 1) % 3]] = 1;
  vertex_active.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) vertex_active[i][k] = vertex_flag[triangles[i][k]];
  // facets: flood fill across inactive edges
  n_facets = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (facet[i] >= 0) continue;
    std::vector<int> stack = {int(i)};
    facet[i] = n_facets;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int u : flat_neighbours[t])
        if (facet[u] < 0) facet[u] = n_facets, stack.push_back(u);
    }
    ++n_facets;
  }
}

void TriangleMesh::append(const TriangleMesh& o) {
  const int base = int(vertices.size());
  vertices.insert(vertices.end(), o.vertices.begin(), o.vertices.end());
  for (auto t : o.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void TriangleMesh::translate(const Vector3d& d) {
  for (auto& v : vertices) v += d;
}

namespace {

TriangleMesh read_ascii(const std::string& text, const std::string& where, double scale) {
  TriangleMesh m;
  std::istringstream in(text);
  std::string word;
  int in_facet = 0, line = 1;
  std::vector<Vector3d> corners;
  while (in >> word) {
    if (word == "vertex") {
      double x, y, z;
      if (!(in >> x >> y >> z)) throw core::InputError(where, "malformed ASCII STL vertex");
      corners.push_back(Vector3d(x, y, z) * scale);
    } else if (word == "endfacet") {
      if (corners.size() != 3) throw core::InputError(where, "ASCII STL facet without three vertices");
      const int base = int(m.vertices.size());
      m.vertices.insert(m.vertices.end(), corners.begin(), corners.end());
      m.triangles.push_back({base, base + 1, base + 2});
      corners.clear();
      ++in_facet;
    }
    (void)line;
  }
  if (m.triangles.empty()) throw core::InputError(where, "ASCII STL holds no facets (truncated?)");
  std::string tail = text.substr(text.size() > 256 ? text.size() - 256 : 0);
  if (tail.find("endsolid") == std::string::npos) throw core::InputError(where, "truncated ASCII STL (no endsolid)");
  return m;
}

}  // namespace

TriangleMesh load_stl(const std::filesystem::path& file, double scale) {
  const std::string where = file.string();
  if (!std::filesystem::exists(file)) throw core::InputError(where, "no such STL file");
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 15) throw core::InputError(where, "too short for an STL file");
  TriangleMesh m;
  std::uint32_t count = 0;
  if (bytes.size() >= 84) std::memcpy(&count, bytes.data() + 80, 4);
  const bool binary_size_matches = bytes.size() >= 84 && bytes.size() == 84 + std::size_t(count) * 50;
  if (!binary_size_matches && bytes.compare(0, 5, "solid") == 0) {
    m = read_ascii(bytes, where, scale);
  } else {
    if (bytes.size() < 84) throw core::InputError(where, "truncated binary STL header");
    if (bytes.size() < 84 + std::size_t(count) * 50)
      throw core::InputError(where, "truncated binary STL: header promises " + std::to_string(count) + " triangles");
    for (std::uint32_t i = 0; i < count; ++i) {
      const char* rec = bytes.data() + 84 + std::size_t(i) * 50;
      const int base = int(m.vertices.size());
      for (int k = 0; k < 3; ++k) {
        float v[3];
        std::memcpy(v, rec + 12 + 12 * k, 12);
        m.vertices.push_back(Vector3d(v[0], v[1], v[2]) * scale);
      }
      m.triangles.push_back({base, base + 1, base + 2});
    }
    if (count == 0) throw core::InputError(where, "binary STL holds no triangles");
  }
  for (const auto& v : m.vertices)
    if (!v.allFinite()) throw core::InputError(where, "STL holds a non-finite coordinate");
  m.finalise();
  return m;
}

std::string to_ascii_stl(const TriangleMesh& m, const std::string& name) {
  std::ostringstream o;
  o.precision(12);
  o << "solid " << name << "\n";
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
    o << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
    for (int k = 0; k < 3; ++k) o << "   vertex " << m.vertices[t[k]].x() << " " << m.vertices[t[k]].y() << " " << m.vertices[t[k]].z() << "\n";
    o << "  endloop\n endfacet\n";
  }
  o << "endsolid " << name << "\n";
  return o.str();
}

TriangleMesh funnel_mesh(const FunnelSpec& f) {
  if (!(f.top_diameter > f.outlet_diameter && f.outlet_diameter > 0 && f.height > 0))
    throw core::InputError("funnel", "needs top_diameter > outlet_diameter > 0 and height > 0");
  TriangleMesh m;
  const int n = std::max(8, f.segments);
  auto ring = [&](double radius, double z) {
    const int base = int(m.vertices.size());
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      m.vertices.push_back(f.outlet_centre + Vector3d(radius * std::cos(a), radius * std::sin(a), z));
    }
    return base;
  };
  auto band = [&](int lo, int hi) {
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      m.triangles.push_back({lo + i, lo + j, hi + j});
      m.triangles.push_back({lo + i, hi + j, hi + i});
    }
  };
  const int outlet = ring(f.outlet_diameter / 2, 0);
  const int top = ring(f.top_diameter / 2, f.height);
  band(outlet, top);
  if (f.pipe_length > 0) band(ring(f.outlet_diameter / 2, -f.pipe_length), outlet);
  m.finalise();
  return m;
}

TriangleMesh box_mesh(const Vector3d& lo, const Vector3d& hi, const std::set<std::string>& open) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const std::string face = std::string(1, char('x' + axis)) + (side ? "+" : "-");
      if (open.count(face)) continue;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const int base = int(m.vertices.size());
      for (int corner = 0; corner < 4; ++corner) {
        Vector3d v;
        v[axis] = side ? hi[axis] : lo[axis];
        v[a1] = (corner == 1 || corner == 2) ? hi[a1] : lo[a1];
        v[a2] = (corner >= 2) ? hi[a2] : lo[a2];
        m.vertices.push_back(v);
      }
      m.triangles.push_back({base, base + 1, base + 2});
      m.triangles.push_back({base, base + 2, base + 3});
    }
  m.finalise();
  return m;
}

}  // namespace geometry
