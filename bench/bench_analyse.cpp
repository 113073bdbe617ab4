// End-to-end analysis of a 6000 x 4000 heap photo, against cv::imread of the same file.
// Reports the time of analyse end to end (all outputs but the report page) against
// cv::imread of the same file; the target is at most 2x. segheap itself runs on huge pages
// (core/huge_pages.hpp): GLIBC_TUNABLES=glibc.malloc.hugetlb=1 measures both sides that way.
//   build/bench/bench_analyse [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analysis/calibration.hpp"
#include "analysis/image_io.hpp"
#include "analysis/pipeline.hpp"
#include "report/analysis_report.hpp"
#include "synth/synthetic_heap.hpp"

namespace {

struct Photo {
  std::filesystem::path dir, image, profile;
  std::vector<cv::Point2d> corners;
  cv::Size2d box_mm;
};

// A 6000 x 4000 JPEG: the 191 mm box at ~27 px/mm inside a frame, 1 mm particles.
const Photo& photo() {
  static Photo p = [] {
    Photo q;
    q.dir = std::filesystem::temp_directory_path() / "segheap-bench";
    std::filesystem::create_directories(q.dir);
    synth::HeapPhotoSpec s;
    s.box_h_mm = 120;
    s.peak_h_mm = 100;
    s.px_per_mm = 6000.0 / (191 + 2 * 16);  // margin = frame + 6 mm each side
    s.light_gradient = 0.25;
    s.noise_sigma = 4;
    const auto h = synth::make_heap_photo(s);
    cv::Mat3b img;
    cv::resize(h.image, img, cv::Size(6000, 4000));  // exact size; the aspect moves slightly
    const double sx = 6000.0 / h.image.cols, sy = 4000.0 / h.image.rows;
    for (auto c : h.corners) q.corners.emplace_back(c.x * sx, c.y * sy);
    q.image = q.dir / "photo.jpg";
    cv::imwrite(q.image.string(), img, {cv::IMWRITE_JPEG_QUALITY, 90});
    q.profile = q.dir / "profile.toml";
    std::ofstream(q.profile) << synth::profile_for(s).to_toml();
    q.box_mm = {s.box_w_mm, s.box_h_mm};
    return q;
  }();
  return p;
}

void BM_Imread(benchmark::State& state) {
  const auto& p = photo();
  for (auto _ : state) benchmark::DoNotOptimize(cv::imread(p.image.string()));
}

// The photo decoded, then rectified through its corners
void BM_DecodeThenRectify(benchmark::State& state) {
  const auto& p = photo();
  analysis::CalibrationRequest r;
  r.corners = p.corners;
  r.box_mm = p.box_mm;
  for (auto _ : state) benchmark::DoNotOptimize(analysis::calibrate(analysis::load_colour_image(p.image), r));
}

// The same, rectified band by band behind the decoder (what analyse does); argument 1: the
// colour upsampled guided by the brightness (--jpeg-colour guided)
void BM_RectifyWhileDecoding(benchmark::State& state) {
  const auto& p = photo();
  const auto colour = state.range(0) ? analysis::JpegColourUpsampling::guided : analysis::JpegColourUpsampling::libjpeg;
  for (auto _ : state) {
    analysis::IncomingImage in(p.image, colour);
    analysis::CalibrationRequest r;
    r.corners = p.corners;
    r.box_mm = p.box_mm;
    r.await_rows = [&in](int n) { return in.await_rows(n); };
    auto c = analysis::calibrate(in.image(), r);
    in.finish();
    benchmark::DoNotOptimize(c);
  }
}

void BM_AnalyseEndToEnd(benchmark::State& state) {
  const auto& p = photo();
  analysis::AnalyseOptions o;
  o.jpeg_colour = state.range(0) ? analysis::JpegColourUpsampling::guided : analysis::JpegColourUpsampling::libjpeg;
  o.image = p.image;
  o.profile = p.profile.string();
  o.calibration.corners = p.corners;
  o.calibration.box_mm = p.box_mm;
  for (auto _ : state) {
    const auto r = analysis::analyse(o);
    report::write_analysis(r, p.dir / "out");
  }
}

}  // namespace

BENCHMARK(BM_Imread)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_DecodeThenRectify)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_RectifyWhileDecoding)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_AnalyseEndToEnd)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(4.0);
BENCHMARK_MAIN();
