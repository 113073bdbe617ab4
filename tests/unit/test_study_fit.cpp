// The calibration trend: exact fits on known points, the target found inside the range only,
// and flat, non-monotone or out-of-range responses reported, never extrapolated.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "study/fit.hpp"
#include "study/run_set.hpp"
#include "support/paths.hpp"

using study::TargetSolution;

TEST(StudyFit, LineThroughExactPointsHasRSquaredOneAndSolvesExactly) {
  // angle = 20 + 150 mu: 21.5, 27.5, 35
  const auto f = study::fit_polynomial({0.01, 0.05, 0.10}, {21.5, 27.5, 35.0}, 1);
  EXPECT_NEAR(f.coefficients[0], 20, 1e-10);
  EXPECT_NEAR(f.coefficients[1], 150, 1e-9);
  EXPECT_NEAR(f.r2, 1, 1e-12);
  const auto s = study::solve_for(f, 33.0, 0.01, 0.10, 0.5);
  ASSERT_EQ(s.kind, TargetSolution::Kind::found) << s.explanation;
  EXPECT_NEAR(s.x, 13.0 / 150, 1e-10);
  EXPECT_NEAR(s.reached_lo, 21.5, 1e-9);
  EXPECT_NEAR(s.reached_hi, 35.0, 1e-9);
}

TEST(StudyFit, LeastSquaresLineOnScatteredPointsMatchesTheClosedForm) {
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0}, y{1.0, 2.9, 5.2, 6.9};
  // by hand: mean x 1.5, mean y 4.0, sxx = 5, sxy = 10.0, so slope 2 and intercept 1
  const auto f = study::fit_polynomial(x, y, 1);
  EXPECT_NEAR(f.coefficients[1], 2.0, 1e-12);
  EXPECT_NEAR(f.coefficients[0], 1.0, 1e-12);
  EXPECT_GT(f.r2, 0.99);
  EXPECT_LT(f.r2, 1.0);
  EXPECT_GT(f.rms_residual, 0);
}

TEST(StudyFit, QuadraticIsExactOnAParabolaAndNeedsFourPoints) {
  const auto f = study::fit_polynomial({0, 1, 2, 3}, {1, 2, 5, 10}, 2);  // 1 + x^2
  EXPECT_NEAR(f.coefficients[0], 1, 1e-10);
  EXPECT_NEAR(f.coefficients[1], 0, 1e-10);
  EXPECT_NEAR(f.coefficients[2], 1, 1e-10);
  EXPECT_NEAR(f.slope(2), 4, 1e-9);
  EXPECT_THROW(study::fit_polynomial({0, 1, 2}, {1, 2, 5}, 2), core::InputError);
  EXPECT_THROW(study::fit_polynomial({0, 1}, {1, 2}, 1), core::InputError);
  EXPECT_THROW(study::fit_polynomial({0, 1, 1}, {1, 2, 2}, 1), core::InputError);  // two distinct x only
  EXPECT_THROW(study::fit_polynomial({0, 1, 2}, {1, 2, 3}, 3), core::InputError);
}

TEST(StudyFit, TargetOutsideTheReachedRangeIsReportedWithWhereToLook) {
  const auto f = study::fit_polynomial({0.01, 0.05, 0.10}, {21.5, 27.5, 35.0}, 1);
  auto s = study::solve_for(f, 40, 0.01, 0.10, 0.5);
  EXPECT_EQ(s.kind, TargetSolution::Kind::above_range);
  EXPECT_NE(s.explanation.find("try values above 0.1"), std::string::npos) << s.explanation;
  s = study::solve_for(f, 15, 0.01, 0.10, 0.5);
  EXPECT_EQ(s.kind, TargetSolution::Kind::below_range);
  EXPECT_NE(s.explanation.find("try values below 0.01"), std::string::npos) << s.explanation;
  // a falling trend: a higher target lies towards smaller values
  const auto g = study::fit_polynomial({0.01, 0.05, 0.10}, {35.0, 27.5, 21.5}, 1);
  s = study::solve_for(g, 40, 0.01, 0.10, 0.5);
  EXPECT_EQ(s.kind, TargetSolution::Kind::above_range);
  EXPECT_NE(s.explanation.find("try values below 0.01"), std::string::npos) << s.explanation;
}

TEST(StudyFit, FlatAndNonMonotoneResponsesAreReportedNotSolved) {
  // the angle does not move with the value (within the 0.5 degree resolution)
  const auto flat = study::fit_polynomial({0.01, 0.05, 0.10}, {30.1, 30.3, 30.2}, 1);
  auto s = study::solve_for(flat, 30.2, 0.01, 0.10, 0.5);
  EXPECT_EQ(s.kind, TargetSolution::Kind::flat) << s.explanation;
  // up then down: a quadratic peaking inside the range
  const auto hump = study::fit_polynomial({0, 1, 2, 3, 4}, {20, 26, 28, 26, 20}, 2);
  s = study::solve_for(hump, 24, 0, 4, 0.5);
  EXPECT_EQ(s.kind, TargetSolution::Kind::not_monotone) << s.explanation;
}

TEST(StudyRuns, ParallelismSharesTheCoresAmongTheRuns) {
  EXPECT_EQ(study::choose_parallelism(3, 2, 0, 0).jobs, 2);
  EXPECT_EQ(study::choose_parallelism(3, 2, 0, 0).threads, 1);
  EXPECT_EQ(study::choose_parallelism(1, 2, 0, 0).jobs, 1);
  EXPECT_EQ(study::choose_parallelism(1, 2, 0, 0).threads, 2);
  EXPECT_EQ(study::choose_parallelism(4, 16, 0, 0).threads, 4);
  EXPECT_EQ(study::choose_parallelism(4, 2, 1, 0).threads, 2);
  EXPECT_EQ(study::choose_parallelism(4, 2, 0, 3).threads, 3);
}

namespace {
void write(const std::filesystem::path& file, const std::string& text) { std::ofstream(file, std::ios::binary) << text; }
}  // namespace

// A run is finished with its summary and final snapshot written and no checkpoint left but the
// end's own: the one its summary names by the checksum a checkpoint ends with (its last 8
// bytes, little-endian), as a run that stopped at its duration leaves it.
TEST(StudyRuns, ARunIsFinishedWithNoCheckpointLeftButTheOneItsSummaryNames) {
  const auto dir = testing_support::scratch("run-finished");
  EXPECT_FALSE(study::run_finished(dir));
  write(dir / "final.snap", "snap");
  write(dir / "summary.json", R"({"stop_reason": "settled"})");
  EXPECT_TRUE(study::run_finished(dir));  // settled: its checkpoint removed
  // an interrupted extension's checkpoint (or any a summary does not name)
  const std::string end = std::string("SEGHEAPC") + std::string(16, '\0') + "\x08\x07\x06\x05\x04\x03\x02\x01";
  write(dir / "checkpoint.bin", end);
  EXPECT_FALSE(study::run_finished(dir));
  write(dir / "summary.json", R"({"stop_reason": "duration", "checkpoint_checksum": "0102030405060708"})");
  EXPECT_TRUE(study::run_finished(dir));
  write(dir / "checkpoint.bin", end.substr(0, end.size() - 1) + "\x02");  // written since
  EXPECT_FALSE(study::run_finished(dir));
  write(dir / "checkpoint.bin", "not a checkpoint, whatever its length");
  EXPECT_FALSE(study::run_finished(dir));
  std::filesystem::remove(dir / "final.snap");
  write(dir / "checkpoint.bin", end);
  EXPECT_FALSE(study::run_finished(dir));  // the end's checkpoint, but no final snapshot
}
