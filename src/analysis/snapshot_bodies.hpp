// A snapshot's bodies as the particle-counting analyses see them: centre of mass,
// volume-equivalent radius and species, with the species names and the box.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "analysis/layer_bins.hpp"
#include "analysis/repose.hpp"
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

namespace analysis {

// The settled heap's free surface from its bodies and the two flank angles, by the same
// line fit as the image method (repose.hpp), so the two are comparable:
// - image: the top edge of the heap mask, column by column of pixels;
// - bodies: free_surface (layer_bins.hpp) of all bodies over the whole depth. Walls are
//   the container's, else the bodies' extent.
// The bulk packing fraction beside it: the solid volume of the bodies whose centre lies at
// least one mean body diameter below the free surface, over that region's volume (the
// container's depth times ∫ max(h(x) − d, 0) dx); the rough top layer, which the surface
// only bounds, is left out. NaN where no column reaches a diameter high.
struct BodyRepose {
  Repose repose;
  std::vector<double> x_mm, h_mm;  // the surface used
  std::size_t bodies = 0;
  double packing_fraction = std::numeric_limits<double>::quiet_NaN();
};
BodyRepose snapshot_repose(const SnapshotBodies& sb);

}  // namespace analysis
