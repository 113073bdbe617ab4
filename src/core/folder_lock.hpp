// One writer per output folder: a second segheap command writing into a folder another one is
// still writing to is refused at once (an advisory lock on DIR/.segheap.lock, released when
// the holder exits, however it exits).
#pragma once
#include <filesystem>

namespace core {

class FolderLock {
 public:
  // Creates `dir` if needed; throws InputError naming it when another process holds it.
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace core
