// `segheap study STUDY.toml`: the paper's workflow on one geometry. Every model's heaps (with
// replicas), the rolling model calibrated first where the file asks, then for each heap its
// angle of repose, the front view rendered and analysed like a photo, the front and middle
// layers counted with their random-mixture baselines; then `compare` across models (and the
// experiment photo), the maps side by side, and study.json with the findings checked against
// the paper. Re-running resumes (runs/ folders are normal simulate folders).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "study/run_set.hpp"

namespace study {

struct StudyOptions {
  std::filesystem::path file;
  std::optional<double> scale;     // overrides the file's
  std::optional<int> replicas;     // overrides the file's
  std::filesystem::path out;       // empty: out/study-NAME
  RunSetOptions runs;
};

struct StudyResult {
  nlohmann::json study;            // what study.json holds
  std::string findings_table;      // models_table and the findings as text, for the terminal
  std::filesystem::path out;
};

StudyResult run_study(const StudyOptions& options);

// Each model of a study.json as text: its angle of repose, then per part (front view, front
// and middle layer) every species' CoV (+- sd over replicas) with its random-mixture CoV.
std::string models_table(const nlohmann::json& study);

// Where run_study writes: options.out, else out/study-NAME (NAME from the study file, read
// and checked here: InputError for a bad one).
std::filesystem::path study_output_folder(const StudyOptions& options);

}  // namespace study
