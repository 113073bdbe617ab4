// Mass properties of a clump: the UNION of overlapping spheres (a plain sum of sphere
// volumes over-counts the overlaps by 5-45 %, see reference/osmesa-and-clumps.md).
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace geometry {

struct Sphere {
  Eigen::Vector3d centre;
  double radius = 0;
};

struct UnionMassProperties {
  double volume = 0;                  // m³
  Eigen::Vector3d centre_of_mass;     // in the input frame
  Eigen::Vector3d principal_inertia;  // per unit density (m⁵), ascending
  Eigen::Matrix3d axes;               // columns: principal axes in the input frame (right-handed)
  Eigen::Vector3d extents;            // extent along each principal axis (m)
  double cell = 0;                    // voxel edge used (0: exact, a single sphere)
};

// Voxel integration on a grid fine enough that the smallest sphere spans >= 24 cells in
// radius (coarsened only where the grid would pass 64 million cells, or the spheres' own
// cells ~1e9); volume within ~0.2 % and the centre of mass within a fraction of a cell. A
// single sphere is computed exactly. Cost: the grid plus each sphere's cells, never cells x
// spheres, so a long chain of small spheres takes a second, not minutes.
UnionMassProperties union_mass_properties(const std::vector<Sphere>& spheres);

// The integration's resolution and cost bounds, process-wide. Only the fuzz targets lower
// them (each input must take milliseconds); segheap itself always uses these defaults.
struct IntegrationLimits {
  double cells_per_radius = 24;  // cells across the smallest sphere's radius
  double max_cells = 64e6;       // grid cells
  double max_visits = 1e9;       // cells marked over all spheres
};
void set_integration_limits(const IntegrationLimits& limits);

// How many separate bodies the spheres form, two spheres joining when they overlap (centres
// closer than the sum of their radii). A clump must be one; `apart`, when given, receives a
// sphere that is not joined to sphere 0.
std::size_t connected_pieces(const std::vector<Sphere>& spheres, std::size_t* apart = nullptr);

// The clump re-expressed in its principal frame: centres moved so the centre of mass is at
// the origin and rotated onto the principal axes (as EDEM and LIGGGHTS expect).
std::vector<Sphere> to_principal_frame(const std::vector<Sphere>& spheres, const UnionMassProperties& props);

}  // namespace geometry
