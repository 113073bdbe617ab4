// What the commands that run heaps as children (calibrate, study) share: their output
// folder's lock, and the way an interruption ends them.
#pragma once
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>

#include "core/folder_lock.hpp"
#include "study/run_set.hpp"

namespace cli {

// The lock is taken when the command first writes, so a refused command leaves no folder
// behind, and held until the returned handle goes.
inline std::shared_ptr<std::unique_ptr<core::FolderLock>> lock_when_writing(study::RunSetOptions& runs,
                                                                           const std::filesystem::path& out) {
  auto lock = std::make_shared<std::unique_ptr<core::FolderLock>>();
  runs.before_writing = [lock, out] {
    if (!*lock) *lock = std::make_unique<core::FolderLock>(out);
  };
  return lock;
}

// Runs `work`; when the heaps were interrupted (each wrote its checkpoint) says so and
// returns true, for the command to exit 1 as `simulate` does.
inline bool interrupted(const std::function<void()>& work) {
  try {
    work();
    return false;
  } catch (const study::Interrupted& e) {
    std::cerr << "segheap: " << e.what() << "\n";
    return true;
  }
}

}  // namespace cli
