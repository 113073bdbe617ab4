#include "study/replicas.hpp"

namespace study {

using nlohmann::json;

Stat stat(const std::vector<double>& v) {
  Stat s;
  if (v.empty()) return s;
  double m = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  s.mean = m;
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - m) * (x - m);
    s.sd = std::sqrt(ss / double(v.size() - 1));
  }
  return s;
}
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json aggregate(const std::vector<json>& results) {
  std::vector<std::string> names;
  for (const auto& s : results.front()["species"]) names.push_back(s["name"]);
  json out = {{"species", json::array()}, {"baseline", {{"species", json::array()}}}};
  for (const auto& n : names) {
    std::vector<double> cov, base, base_sd;
    for (const auto& r : results) {
      for (const auto& s : r["species"])
        if (s["name"] == n && s["cov"].is_number()) cov.push_back(s["cov"]);
      for (const auto& s : r["baseline"]["species"])
        if (s["name"] == n && s["cov"].is_number()) base.push_back(s["cov"]), base_sd.push_back(s.value("cov_sd", NAN));
    }
    const Stat c = stat(cov), b = stat(base), bs = stat(base_sd);
    out["species"].push_back({{"name", n}, {"cov", num(c.mean)}, {"cov_sd", num(c.sd)}, {"replicas", cov}});
    out["baseline"]["species"].push_back({{"name", n}, {"cov", num(b.mean)}, {"cov_sd", num(bs.mean)}});
  }
  return out;
}

namespace {
// one species' CoV in each replica, as aggregate() keeps them
std::vector<double> replica_values(const json& agg, const std::string& species) {
  std::vector<double> v;
  for (const auto& s : agg["species"])
    if (s["name"] == species)
      for (const auto& x : s["replicas"]) v.push_back(x);
  return v;
}
}  // namespace

json beyond_scatter(const json& a, const json& b, const std::string& species) {
  const auto va = replica_values(a, species), vb = replica_values(b, species);
  if (va.size() < 2 || vb.size() < 2) return nullptr;
  const Stat sa = stat(va), sb = stat(vb);
  const double se = std::sqrt(sa.sd * sa.sd / double(va.size()) + sb.sd * sb.sd / double(vb.size()));
  return std::abs(sa.mean - sb.mean) > 2 * se;
}

json beyond_scatter_of_baseline(const json& agg, const std::string& species) {
  const auto v = replica_values(agg, species);
  const double base = cov_of(agg, species, "baseline");
  if (v.size() < 2 || !std::isfinite(base)) return nullptr;
  const Stat st = stat(v);
  return std::abs(st.mean - base) > 2 * st.sd / std::sqrt(double(v.size()));
}

double cov_of(const json& agg, const std::string& species, const char* part) {
  const auto& list = std::string(part) == "baseline" ? agg["baseline"]["species"] : agg["species"];
  for (const auto& s : list)
    if (s["name"] == species && s["cov"].is_number()) return s["cov"];
  return NAN;
}

}  // namespace study
