// result.json's blocks shared by `analyse` and `layers`: the mixing indices of a set of
// bins (with their formulas and sources) and the CoV's spread over shifted bin grids.
#pragma once
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/mixing_indices.hpp"
#include "analysis/offset_spread.hpp"

namespace report {

// {definitions: {lacey: {formula, source}, ...}, species: [{name, variance, segregated_variance,
// random_variance, lacey, danckwerts, cov_over_random}]}; an undefined index is null.
nlohmann::json mixing_indices_json(const std::vector<analysis::MixingIndices>& indices);

// {steps, step_mm, bins_used_min, bins_used_max, rule, species: [{name, anchored, mean, min, max, sd, offsets}],
// offsets: [{dx_mm, dy_mm, bins_used, cov: [...]}]}; anchored: the CoV at offset (0, 0).
nlohmann::json grid_offsets_json(const analysis::GridOffsets& g);

// An index for JSON (null when undefined or not finite) and for a table ("-" then, else 3 decimals).
nlohmann::json number_or_null(const std::optional<double>& v);
std::string index_text(const std::optional<double>& v);

// Terminal lines: per species, Lacey, Danckwerts, CoV/random and the CoV's range over the offsets.
std::string indices_text(const std::vector<analysis::MixingIndices>& indices, const std::optional<analysis::GridOffsets>& g,
                         const char* indent);

}  // namespace report
