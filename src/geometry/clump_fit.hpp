// Clump templates built from stated shape assumptions (X-ray scans are not available):
// an elongated granule (TAED) or an irregular lumpy body (BP), scaled so the UNION's
// volume-equivalent diameter is the real particle's, and put in its principal frame.
#pragma once
#include <string>
#include <vector>

#include "geometry/clump_mass.hpp"

namespace geometry {

enum class ClumpKind { Elongated, Lumpy };
ClumpKind parse_clump_kind(const std::string& text);  // core::InputError("--kind")
const char* to_string(ClumpKind k);

struct ClumpFitSpec {
  ClumpKind kind = ClumpKind::Elongated;
  int spheres = 5;
  double d_eq = 938e-6;   // target volume-equivalent diameter of the union, m
  double aspect = 1.6;    // elongated: length / width of the granule
  double lumpiness = 0.55;  // lumpy: satellite centres at this fraction of the core radius out
  unsigned long seed = 1;   // jitter of sphere positions and sizes
};

// Elongated: spheres on a (slightly jittered) axis, radii tapering to the ends, spanning
// `aspect` times the width. Lumpy: a core sphere and spheres-1 satellites spread evenly
// (Fibonacci directions, jittered) at `lumpiness` x the core radius, radii 0.5-0.7 x the
// core's. One sphere: the volume-equivalent sphere. The result is scaled until the union
// volume is the target's within 0.1 %.
std::vector<Sphere> fit_clump(const ClumpFitSpec& spec);

// Surface area of the union: each sphere's area not inside another sphere, by
// `samples_per_sphere` evenly spread surface points.
double union_surface_area(const std::vector<Sphere>& spheres, int samples_per_sphere = 20000);

}  // namespace geometry
