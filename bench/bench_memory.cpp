// Memory of a 100,000-clump state (5 spheres each, a loose lattice in a box), neighbour
// list built: bytes per sphere, and the projection for the paper's heap (110,000 clumps,
// ~700,000 spheres), which must fit in 2 GiB.
//   build/bench/bench_memory
#include <cstdio>
#include <string>

#include "dem/state.hpp"
#include "dem/step.hpp"
#include "scenario/scenario.hpp"

int main() {
  std::string text =
      "[simulation]\nduration = 0.01\ntime_step = 2e-6\ndomain = { min = [0.0, 0.0, 0.0], max = [0.2, 0.016, 0.4] }\n"
      "[[material]]\nname = \"M\"\ndensity = 1000.0\nshear_modulus = 10e6\npoisson_ratio = 0.25\n"
      "[[interaction]]\nmaterials = [\"M\", \"M\"]\nrestitution = 0.3\nsliding_friction = 0.5\nrolling_friction = 0.01\n"
      "rolling_model = \"cdt\"\n"
      "[[shape]]\nname = \"c5\"\nmaterial = \"M\"\nspheres = [[0.0, 0.0, 0.0, 4e-4], [4e-4, 0.0, 0.0, 3e-4], "
      "[-4e-4, 0.0, 0.0, 3e-4], [0.0, 3.5e-4, 0.0, 3e-4], [0.0, 0.0, 3.5e-4, 3e-4]]\n"
      "[[wall]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.016, 0.4]\nopen = [\"z+\"]\nmaterial = \"M\"\n";
  // 100,000 bodies 1.2 mm apart: neighbours within reach as in a packed bed (denser than
  // a real bed, so the neighbour list is if anything over-counted)
  int count = 0;
  for (int k = 0; k < 400 && count < 100000; ++k)
    for (int j = 0; j < 12 && count < 100000; ++j)
      for (int i = 0; i < 160 && count < 100000; ++i, ++count)
        text += "[[particle]]\nshape = \"c5\"\nposition = [" + std::to_string(0.0009 + 0.0012 * i) + ", " +
                std::to_string(0.0009 + 0.0012 * j) + ", " + std::to_string(0.0009 + 0.0012 * k) + "]\n";
  const auto model = scenario::compile_scenario_text(text, "memory.toml");
  dem::State s = dem::initial_state(model);
  dem::compute_forces(model, s);
  const double bytes = double(dem::state_bytes(s));
  const double per_sphere = bytes / double(s.n_spheres());
  std::printf("%zu bodies, %zu spheres, %zu listed pairs: %.1f MiB, %.0f bytes per sphere\n", s.n_bodies(), s.n_spheres(),
              s.neighbours.partner.size(), bytes / 1048576.0, per_sphere);
  std::printf("paper heap (110,000 clumps, ~700,000 spheres): %.0f MiB projected (limit 2048 MiB)\n",
              per_sphere * 700000 / 1048576.0);
  return 0;
}
