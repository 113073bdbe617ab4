// Checkpoints (`simulate --resume`): read (with a valid checksum appended, see
// fuzz_support.hpp), their scenario compiled, the state checked against it as the resume does,
// and, when the check passes, two steps run: every index the file holds is used by a step.
#include "dem/simulation.hpp"
#include "dem/state.hpp"
#include "fuzz_support.hpp"
#include "scenario/scenario.hpp"
#include "snapshot/checkpoint.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::fast_compile();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = fuzz::with_checksum(data, size);
  const auto file = fuzz::scratch_file("checkpoint.bin", reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  fuzz::expect_clean_errors([&] {
    auto [record, state] = snapshot::read_checkpoint(file);
    dem::Model model = scenario::compile_scenario_text(record.scenario_text, "scenario.toml", fuzz::scratch_dir());
    if (!dem::check_state(model, state).empty()) return;  // refused, as the resume refuses it
    // (each input fast and small: a factory could insert up to simulation.max_spheres)
    if (state.n_spheres() > 2000 || !model.factories.empty()) return;
    dem::RunOptions options;
    options.duration = state.time + 2 * model.time_step;
    options.resumed = true;
    options.threads = 1;
    options.adapt_threads = false;
    dem::run(model, state, options);
  });
  return 0;
}
