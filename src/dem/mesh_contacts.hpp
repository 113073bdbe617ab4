// Sphere-mesh contacts without double counting. A sphere near a mesh can be closest to a
// face, an edge or a vertex of several triangles at once; only true local minima of the
// distance are contacts. Candidates are taken in the order faces, edges, vertices: a face
// contact blocks its triangle's edges and vertices, an edge contact its two vertices, and
// a feature already taken (the shared edge of two triangles, say) is not taken twice. A
// sphere rolling across the seam of two coplanar triangles therefore feels one flat face,
// as on a plane wall; at a real crease it feels the crease once.
#pragma once
#include "dem/model.hpp"
#include "dem/state.hpp"
#include "dem/step.hpp"

namespace dem {

// Adds the mesh-wall forces on sphere i to f and t (torque about the sphere centre);
// updates the worst-overlap diagnostics and the contact count. Only for a sphere with a
// triangle listed at the last build (mesh_start[i] < mesh_start[i + 1]): the step tests that
// before the call, as most spheres have none (their slots were freed at the build).
void add_mesh_contacts(const Model& model, State& state, std::int64_t i, Vec3& f, Vec3& t, double& worst,
                       std::int64_t& worst_sphere, int& contacts);

// Candidate triangles for every sphere (within radius + skin), called by the list rebuild.
void build_mesh_candidates(const Model& model, State& state, const Vec3& grid_origin, double cell, int nx, int ny, int nz);

}  // namespace dem
