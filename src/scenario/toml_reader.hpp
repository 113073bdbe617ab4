// Typed access to a TOML table that reports every problem as file:line: key, and rejects
// keys it was not asked about (so a typo is an error, not a silently ignored setting).
#pragma once
#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "core/error.hpp"
#include "geometry/clump_mass.hpp"

namespace scenario {

class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string prefix)
      : t_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

  std::string where(const std::string& key) const {
    const toml::node* n = t_.get(key);
    const auto& src = n ? n->source() : t_.source();
    // a table merged in from an included file names that file
    const std::string& file = src.path && !src.path->empty() ? *src.path : file_;
    return file + ":" + std::to_string(src.begin.line) + ": " + prefix_ + key;
  }
  bool has(const std::string& key) {
    used_.insert(key);
    return t_.contains(key);
  }
  const toml::node* node(const std::string& key) {
    used_.insert(key);
    return t_.get(key);
  }
  double number(const std::string& key, std::optional<double> fallback = std::nullopt) {
    const toml::node* n = node(key);
    if (!n) {
      if (fallback) return *fallback;
      throw core::InputError(where(key), "missing (a number)");
    }
    if (auto v = n->value<double>()) {
      if (!std::isfinite(*v)) throw core::InputError(where(key), "must be a finite number");
      return *v;
    }
    throw core::InputError(where(key), "expected a number");
  }
  // A modulus: a finite number, or inf (a rigid wall)
  double modulus(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) throw core::InputError(where(key), "missing (a number)");
    const auto v = n->value<double>();
    if (!v) throw core::InputError(where(key), "expected a number");
    if (std::isnan(*v)) throw core::InputError(where(key), "must be a number (inf for a rigid wall), not nan");
    return *v;
  }
  std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
    const toml::node* n = node(key);
    if (!n) {
      if (fallback) return *fallback;
      throw core::InputError(where(key), "missing (a string)");
    }
    if (auto v = n->value<std::string>()) return *v;
    throw core::InputError(where(key), "expected a string");
  }
  std::vector<double> numbers(const std::string& key, std::size_t count) {
    const toml::node* n = node(key);
    if (!n) throw core::InputError(where(key), "missing (a list of " + std::to_string(count) + " numbers)");
    return numbers_of(*n, key, count);
  }
  std::vector<double> numbers_of(const toml::node& n, const std::string& key, std::size_t count) const {
    const auto* a = n.as_array();
    if (!a || (count && a->size() != count))
      throw core::InputError(where(key), "expected a list of " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (const auto& e : *a) {
      auto d = e.value<double>();
      if (!d) throw core::InputError(where(key), "expected numbers in the list");
      if (!std::isfinite(*d)) throw core::InputError(where(key), "expected finite numbers in the list");
      v.push_back(*d);
    }
    return v;
  }
  // `key = [[x, y, z, r], ...]` in metres, every radius > 0.
  std::vector<geometry::Sphere> spheres(const std::string& key) {
    const toml::node* n = node(key);
    const auto* a = n ? n->as_array() : nullptr;
    if (!a || a->empty()) throw core::InputError(where(key), "expected a list of [x, y, z, r] spheres (metres)");
    std::vector<geometry::Sphere> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto v = numbers_of((*a)[i], key + "[" + std::to_string(i) + "]", 4);
      if (!(v[3] > 0)) throw core::InputError(where(key), "sphere " + std::to_string(i) + " has radius <= 0");
      out.push_back({Eigen::Vector3d(v[0], v[1], v[2]), v[3]});
    }
    return out;
  }
  // After reading: any key not asked about is an error.
  void reject_unknown() const {
    for (const auto& [k, v] : t_)
      if (!used_.count(std::string(k.str())))
        throw core::InputError(file_ + ":" + std::to_string(v.source().begin.line) + ": " + prefix_ + std::string(k.str()),
                               "unknown key");
  }
  const std::string& file() const { return file_; }

 private:
  const toml::table& t_;
  std::string file_, prefix_;
  std::set<std::string> used_;
};

}  // namespace scenario
