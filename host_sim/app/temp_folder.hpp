// A temporary folder under /tmp for host tools (bench's recordings,
// budget-check's rendered sets and callgrind dumps), removed with
// everything in it when destroyed.
#pragma once
#include <string>

namespace loom::host {

// Removes `dir` and everything under it (best effort: what cannot be removed stays).
void remove_folder_tree(const std::string& dir);

class TempFolder {
 public:
  // mkdtemp("/tmp/<prefix>-XXXXXX"); ok() is false when it failed.
  explicit TempFolder(const char* prefix);
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  ~TempFolder() {
    if (!dir_.empty()) remove_folder_tree(dir_);
  }
  bool ok() const { return !dir_.empty(); }
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
};

}  // namespace loom::host
