// A study's figures over replicas (the same model run with other seeds): mean and sample sd,
// per species, and whether two models differ by more than that scatter.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace study {

struct Stat {
  double mean = NAN, sd = NAN;  // sd with n - 1; NaN with fewer than two values
};
Stat stat(const std::vector<double>& values);

// A finite number, else JSON null.
nlohmann::json num(double v);

// Per species, the CoV over replicas (mean, sd, the values) and the random-mixture baseline
// (mean CoV and mean sd), from result.json-like objects
// ({species: [{name, cov}], baseline: {species: [{name, cov, cov_sd}]}}), species named by
// the first.
nlohmann::json aggregate(const std::vector<nlohmann::json>& results);

// One species' mean CoV in an aggregate (part "species" or "baseline"); NaN when absent.
double cov_of(const nlohmann::json& aggregate, const std::string& species, const char* part = "species");

// Whether two aggregates differ in one species' CoV by more than their replicas' scatter: the
// means more than two standard errors of their difference apart (Welch). Null with fewer than
// two replicas on either side (no scatter to judge by).
nlohmann::json beyond_scatter(const nlohmann::json& a, const nlohmann::json& b, const std::string& species);

// Whether one species' CoV over replicas differs from its random-mixture CoV by more than two
// standard errors of its mean. Null with fewer than two replicas.
nlohmann::json beyond_scatter_of_baseline(const nlohmann::json& aggregate, const std::string& species);

}  // namespace study
