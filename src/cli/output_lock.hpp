// The output folder's lock for the commands that run heaps (calibrate, study): taken when the
// command first writes, so a refused command leaves no folder behind, and held until the
// returned handle goes.
#pragma once
#include <filesystem>
#include <memory>

#include "core/folder_lock.hpp"
#include "study/run_set.hpp"

namespace cli {

inline std::shared_ptr<std::unique_ptr<core::FolderLock>> lock_when_writing(study::RunSetOptions& runs,
                                                                           const std::filesystem::path& out) {
  auto lock = std::make_shared<std::unique_ptr<core::FolderLock>>();
  runs.before_writing = [lock, out] {
    if (!*lock) *lock = std::make_unique<core::FolderLock>(out);
  };
  return lock;
}

}  // namespace cli
