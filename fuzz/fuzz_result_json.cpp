// result.json of analyse or layers, as `compare` reads it: entries loaded, compared, and the
// comparison written as text, CSV and JSON; then as `report` reads it: the HTML page of the
// folder that holds it.
#include "fuzz_support.hpp"
#include "report/comparison.hpp"
#include "report/html_report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::scratch_file("result.json", data, size);
  fuzz::expect_clean_errors([&] {
    const auto loaded = report::load_compare_entries(file);
    auto entries = loaded;  // compared with itself: two entries at least
    entries.insert(entries.end(), loaded.begin(), loaded.end());
    const report::Comparison c = report::compare(entries, std::nullopt);
    (void)report::comparison_text(c);
    (void)report::comparison_csv(c);
    (void)report::comparison_json(c);
  });
  fuzz::expect_clean_errors([&] {
    report::ReportOptions o;
    o.folders = {file.parent_path()};
    o.out = file.parent_path() / "report.html";
    (void)report::html_report(o);
  });
  return 0;
}
