// `segheap shape info FILE` and `segheap shape fit`: clump templates and their properties.
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "geometry/clump_fit.hpp"
#include "scenario/shape_file.hpp"

namespace cli {

namespace {
struct FitArgs {
  std::string kind = "elongated", name, material, out;
  int spheres = 5;
  double d_eq_um = 938, aspect = 1.6, lumpiness = 0.55, density = 1000;
  unsigned long seed = 1;
};
}  // namespace

Action add_shape(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto density = std::make_shared<double>(1000.0);
  auto fit = std::make_shared<FitArgs>();
  auto* cmd = app.add_subcommand("shape", "Clump templates: build them, and the mass properties of the union of their spheres");
  cmd->require_subcommand(1);
  auto* info = cmd->add_subcommand("info", "Volume, centre of mass, principal inertia, extents, sphericity of a shape file");
  info->add_option("FILE", *file, "shape file (TOML: name, spheres = [[x, y, z, r], ...] in metres)")->required();
  info->add_option("--density", *density, "density for mass and inertia, kg/m³")->capture_default_str();
  auto* f = cmd->add_subcommand("fit", "Build a clump from a shape assumption, scaled to a volume-equivalent diameter");
  f->add_option("--kind", fit->kind, "elongated (a granule, e.g. TAED) | lumpy (an irregular body, e.g. BP)")->capture_default_str();
  f->add_option("--spheres", fit->spheres, "spheres in the clump")->capture_default_str();
  f->add_option("--d-eq-um", fit->d_eq_um, "volume-equivalent diameter of the union, µm")->capture_default_str();
  f->add_option("--aspect", fit->aspect, "elongated: length / width")->capture_default_str();
  f->add_option("--lumpiness", fit->lumpiness, "lumpy: satellite distance / core radius")->capture_default_str();
  f->add_option("--seed", fit->seed, "jitter seed")->capture_default_str();
  f->add_option("--name", fit->name, "shape name")->required();
  f->add_option("--material", fit->material, "material name written into the file");
  f->add_option("--density", fit->density, "density for the reported mass and inertia, kg/m³")->capture_default_str();
  f->add_option("--out", fit->out, "shape file to write (default: print it)");
  return [cmd, info, file, density, fit] {
    if (cmd->got_subcommand(info)) {
      if (!(*density > 0)) throw core::InputError("--density", "must be > 0");
      std::cout << scenario::shape_report(scenario::load_shape_file(*file), *density);
      return 0;
    }
    if (!(fit->density > 0)) throw core::InputError("--density", "must be > 0");
    geometry::ClumpFitSpec spec;
    spec.kind = geometry::parse_clump_kind(fit->kind);
    spec.spheres = fit->spheres;
    spec.d_eq = fit->d_eq_um * 1e-6;
    spec.aspect = fit->aspect;
    spec.lumpiness = fit->lumpiness;
    spec.seed = fit->seed;
    scenario::ShapeFile shape{fit->name, fit->material, geometry::fit_clump(spec)};
    std::ostringstream how;
    how << "Clump template " << fit->name << ", made by:\n  segheap shape fit --kind " << fit->kind << " --spheres " << fit->spheres
        << " --d-eq-um " << fit->d_eq_um << " --aspect " << fit->aspect << " --lumpiness " << fit->lumpiness << " --seed "
        << fit->seed << " --name " << fit->name << (fit->material.empty() ? "" : " --material " + fit->material) << "\n"
        << "No X-ray scan is available: the shape is an assumption ("
        << (spec.kind == geometry::ClumpKind::Elongated ? "an elongated granule: spheres on an axis, tapering to the ends"
                                                        : "an irregular lumpy body: a core sphere with satellites")
        << "),\nscaled so the union of the spheres has the volume-equivalent diameter above.\n\n"
        << scenario::shape_report(shape, fit->density);
    const std::string text = scenario::shape_file_toml(shape, how.str());
    if (fit->out.empty()) {
      std::cout << text;
    } else {
      core::write_file_atomic(fit->out, text);
      std::cout << scenario::shape_report(shape, fit->density) << "written to " << fit->out << "\n";
    }
    return 0;
  };
}

}  // namespace cli
