// Triangle meshes for walls: STL files (binary and ASCII), generated funnels and boxes, and
// the edge/vertex bookkeeping that lets a sphere roll across a mesh as across a plane.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace geometry {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  // derived by finalise():
  std::vector<Eigen::Vector3d> normals;        // (n_triangles) unit, (b − a) × (c − a)
  std::vector<std::array<char, 3>> edge_active;    // edge k = (v_k, v_k+1): boundary or a real crease
  std::vector<std::array<char, 3>> vertex_active;  // corner k: touches an active edge
  std::vector<int> facet;                      // coplanar connected triangles share a facet id
  int n_facets = 0;

  // Computes normals, edge/vertex activity (an edge between two triangles that are coplanar
  // to within ~0.5° is inactive: a sphere crossing it feels one flat face) and facets.
  // Drops degenerate (zero-area) triangles.
  void finalise();
  void append(const TriangleMesh& other);
  void translate(const Eigen::Vector3d& d);
};

// Reads binary or ASCII STL (detected from the content), scaled by `scale` (e.g. 0.001 for
// a file in mm). Throws core::InputError naming the file on truncated or malformed data.
TriangleMesh load_stl(const std::filesystem::path& file, double scale = 1.0);
std::string to_ascii_stl(const TriangleMesh& mesh, const std::string& name);

struct FunnelSpec {
  double top_diameter = 0, outlet_diameter = 0, height = 0;  // cone, m
  Eigen::Vector3d outlet_centre = Eigen::Vector3d::Zero();    // centre of the outlet (cone bottom)
  double pipe_length = 0;                                      // optional straight pipe below the outlet
  int segments = 48;                                           // around the circumference
};
// An open cone (plus pipe) with its axis along z; both ends open.
TriangleMesh funnel_mesh(const FunnelSpec& spec);

// The faces of an axis-aligned box as triangles, two per face; `open` faces ("x-", "z+", ...)
// left out.
TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::set<std::string>& open);

// Closest point of triangle (a, b, c) to p, and which feature it lies on:
// 0 = face interior, 1..3 = edge ab, bc, ca, 4..6 = vertex a, b, c.
struct ClosestPoint {
  Eigen::Vector3d point;
  int feature = 0;
};
ClosestPoint closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c);

}  // namespace geometry
