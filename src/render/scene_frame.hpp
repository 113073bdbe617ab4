// SceneFrame: all the renderer sees — spheres in species colours and an orthographic
// camera looking through one wall of the box. Built from a snapshot (segheap's own, or one
// imported from LIGGGHTS); the renderer knows nothing of bodies, DEM or analysis.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "snapshot/snapshot.hpp"

namespace render {

using Rgb = std::array<std::uint8_t, 3>;

enum class View { Front, Mid, Back };
View parse_view(const std::string& text);  // "front" | "mid" | "back"; InputError("--view") otherwise
const char* to_string(View v);

struct Species {
  std::string name;
  Rgb colour{};
  double diameter_mm = 0;  // mean volume-equivalent diameter of its bodies (random-mixture baseline)
};

struct Sphere {
  std::array<double, 3> centre{};  // world, m
  double radius = 0;               // m
  std::uint32_t species = 0;
};

// Orthographic camera in the box frame (x across, y into the box, z up). The image spans
// x in [x_min, x_max] and z in [z_min, z_max]; the front view looks along +y (through the
// front wall y = 0), the back view along -y (mirrored, as seen from behind), and the mid
// view is the front view with everything in front of y = cut_y removed (spheres the cut
// plane passes through show their cross-section).
struct Camera {
  View view = View::Front;
  double px_per_mm = 10;
  double x_min = 0, x_max = 0, z_min = 0, z_max = 0;  // m
  double y_min = 0, y_max = 0;                        // depth extent of the box (or the bodies), m
  double cut_y = 0;                                   // mid view only, m
  int width() const;
  int height() const;
  double px_per_m() const { return px_per_mm * 1000.0; }
  // Box bottom-left (x = x_min, z = z_min; seen from behind for the back view) in image
  // pixels, x right and y down, pixel edges at integers.
  std::array<double, 2> origin_px() const;
};

struct SceneFrame {
  std::vector<Species> species;
  std::vector<Sphere> spheres;
  Camera camera;
  Rgb background{25, 25, 28};
  bool has_container = false;  // the image frames the box; else the bodies' bounds
  double time = 0;             // s, of the snapshot
};

struct FrameOptions {
  View view = View::Front;
  double px_per_mm = 10;
  std::optional<Rgb> background;
};

// Every sphere of every body, coloured by its material (the material's colour from the
// scenario, else a fixed palette by material index). Throws core::InputError naming
// `where` when the image would be empty or larger than 16384 px a side, or when a species
// colour cannot be told from the background.
SceneFrame frame_from_snapshot(const snapshot::Snapshot& snap, const FrameOptions& options, const std::string& where);

}  // namespace render
