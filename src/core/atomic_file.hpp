// Writing outputs so that a failure never leaves half a file or half a result set.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace core {

// Writes `content` to a temporary file beside `path`, then renames it over `path`.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
// Removes what write_file_atomic leaves when its process is killed mid-write (NAME.tmp-PID-N
// whose process has ended) in `dir`, not below it: a checkpoint's temporary is as large as the
// checkpoint. Returns how many it removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

// Collects an output set in a hidden staging folder inside `out_dir`; commit() moves every
// file into place (each move a rename), so readers see either the old set or the new one
// file by file, never a truncated file. An uncommitted staging folder is removed on
// destruction, so an error mid-way leaves nothing behind; staging folders left by a process
// that was killed are removed by the next one in that folder.
// With a `set` name (e.g. "analyse"), commit() also records the files it placed in
// OUT/.segheap-SET.outputs and removes those the previous commit of that set placed and this
// one did not (a re-run with other species leaves no stale map of the old ones).
class StagedOutput {
 public:
  explicit StagedOutput(std::filesystem::path out_dir, std::string set = "");
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  // Path inside the staging folder for an output named `name` (a plain file name).
  std::filesystem::path path(const std::string& name);
  void write(const std::string& name, const std::string& content);
  // Moves the staged files into out_dir; returns their final paths in creation order.
  std::vector<std::filesystem::path> commit();

 private:
  std::filesystem::path out_dir_;
  std::filesystem::path staging_;
  std::vector<std::string> names_;
  std::string set_;
  bool created_out_dir_ = false;
  bool committed_ = false;
};

}  // namespace core
