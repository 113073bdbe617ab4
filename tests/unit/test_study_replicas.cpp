// A study's figures over replicas: mean and sample sd, the per-species aggregate of
// result.json-like objects, and the test of whether two models differ beyond their scatter.
#include <gtest/gtest.h>

#include "study/replicas.hpp"

using nlohmann::json;

namespace {
// a result.json as analyse/layers write it, with one CoV and baseline per species
json result(double taed, double bp, double base_taed = 0.14, double base_bp = 0.15) {
  return {{"species", {{{"name", "TAED"}, {"cov", taed}}, {{"name", "BP"}, {"cov", bp}}}},
          {"baseline",
           {{"species", {{{"name", "TAED"}, {"cov", base_taed}, {"cov_sd", 0.01}}, {{"name", "BP"}, {"cov", base_bp}, {"cov_sd", 0.02}}}}}}};
}
json aggregate_of(std::vector<double> taed) {
  std::vector<json> r;
  for (double t : taed) r.push_back(result(t, 0.2));
  return study::aggregate(r);
}
}  // namespace

TEST(StudyReplicas, MeanAndSampleStandardDeviation) {
  const auto s = study::stat({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);  // n - 1: sqrt((1 + 0 + 1) / 2)
  EXPECT_TRUE(std::isnan(study::stat({4.0}).sd));
  EXPECT_TRUE(std::isnan(study::stat({}).mean));
}

TEST(StudyReplicas, AggregateKeepsEverySpeciesValuesAndBaselines) {
  const json a = study::aggregate({result(0.10, 0.30, 0.12), result(0.20, 0.34, 0.16)});
  EXPECT_NEAR(study::cov_of(a, "TAED"), 0.15, 1e-12);
  EXPECT_NEAR(study::cov_of(a, "BP"), 0.32, 1e-12);
  EXPECT_NEAR(study::cov_of(a, "TAED", "baseline"), 0.14, 1e-12);
  EXPECT_NEAR(a["species"][0]["cov_sd"].get<double>(), std::sqrt(0.005), 1e-12);
  EXPECT_EQ(a["species"][0]["replicas"], json({0.10, 0.20}));
  EXPECT_TRUE(std::isnan(study::cov_of(a, "oats")));
  // one replica: no sd (null in study.json), never 0
  EXPECT_TRUE(study::aggregate({result(0.1, 0.2)})["species"][0]["cov_sd"].is_null());
}

TEST(StudyReplicas, DifferenceBeyondScatterNeedsTwoStandardErrors) {
  // means 0.105 and 0.205, sd 0.00707 each: se of the difference 0.00707, difference 14 se
  EXPECT_EQ(study::beyond_scatter(aggregate_of({0.10, 0.11}), aggregate_of({0.20, 0.21}), "TAED"), json(true));
  // means 0.20 and 0.225, sd 0.141 and 0.035: se 0.103, difference 0.24 se
  EXPECT_EQ(study::beyond_scatter(aggregate_of({0.10, 0.30}), aggregate_of({0.20, 0.25}), "TAED"), json(false));
  // single runs: nothing to judge by
  EXPECT_TRUE(study::beyond_scatter(aggregate_of({0.10}), aggregate_of({0.20, 0.21}), "TAED").is_null());
  EXPECT_TRUE(study::beyond_scatter(aggregate_of({0.10, 0.11}), aggregate_of({0.20, 0.21}), "oats").is_null());
}

TEST(StudyReplicas, CovAgainstItsRandomBaselineBeyondScatter) {
  // TAED CoVs 0.20 and 0.21 against a random 0.14: 12 standard errors above
  EXPECT_EQ(study::beyond_scatter_of_baseline(aggregate_of({0.20, 0.21}), "TAED"), json(true));
  // 0.10 and 0.20 (mean 0.15, se 0.05) against 0.14: within
  EXPECT_EQ(study::beyond_scatter_of_baseline(aggregate_of({0.10, 0.20}), "TAED"), json(false));
  EXPECT_TRUE(study::beyond_scatter_of_baseline(aggregate_of({0.20}), "TAED").is_null());
}
