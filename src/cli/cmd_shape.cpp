// `segheap shape info FILE`: union mass properties of a clump template.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "scenario/shape_file.hpp"

namespace cli {

Action add_shape(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto density = std::make_shared<double>(1000.0);
  auto* cmd = app.add_subcommand("shape", "Clump templates: mass properties of the union of their spheres");
  cmd->require_subcommand(1);
  auto* info = cmd->add_subcommand("info", "Volume, centre of mass, principal inertia, extents of a shape file");
  info->add_option("FILE", *file, "shape file (TOML: name, spheres = [[x, y, z, r], ...] in metres)")->required();
  info->add_option("--density", *density, "density for mass and inertia, kg/m³")->capture_default_str();
  return [file, density] {
    if (!(*density > 0)) throw core::InputError("--density", "must be > 0");
    std::cout << scenario::shape_report(scenario::load_shape_file(*file), *density);
    return 0;
  };
}

}  // namespace cli
