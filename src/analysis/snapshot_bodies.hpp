// A snapshot's bodies as the particle-counting analyses see them: centre of mass,
// volume-equivalent radius and species, with the species names and the box.
#pragma once
#include <string>
#include <vector>

#include "analysis/layer_bins.hpp"
#include "snapshot/snapshot.hpp"

namespace analysis {

struct SnapshotBodies {
  std::vector<CountedBody> bodies;
  std::vector<std::string> names;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, floor_z = 0;  // the container, else the bodies' bounds (m)
  bool has_container = false;
};

SnapshotBodies snapshot_bodies(const snapshot::Snapshot& snap);

}  // namespace analysis
