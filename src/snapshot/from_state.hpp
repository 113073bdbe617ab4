// Snapshots and tables from a running DEM state.
#pragma once
#include <string>

#include "dem/model.hpp"
#include "dem/state.hpp"
#include "snapshot/snapshot.hpp"

namespace snapshot {

// The model's container, materials and shapes, with no bodies: what every snapshot of its
// runs shares (and what an exported LIGGGHTS deck's type map carries).
Snapshot skeleton(const dem::Model& model);

// The live bodies of `state`, with the model's materials and shapes.
Snapshot from_state(const dem::Model& model, const dem::State& state);

// final.csv (DESIGN.md): id,shape,material,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz per live body.
// Position is the centre of mass; the quaternion turns the shape as written in its file or
// [[shape]] table into the world frame.
std::string final_csv(const dem::Model& model, const dem::State& state);

}  // namespace snapshot
