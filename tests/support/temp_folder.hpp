// Test support: a fresh folder under /tmp (mkdtemp) that is removed, with
// the files written into it, when the test ends; and byte-exact file writers
// for malformed inputs.
#pragma once
#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace loom::test {

class TempFolder {
 public:
  TempFolder() {
    char pattern[] = "/tmp/loom_test_XXXXXX";
    if (::mkdtemp(pattern) != nullptr) path_ = pattern;
  }
  ~TempFolder() {
    if (!path_.empty()) remove_tree(path_);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  // Removes a folder and everything below it (replays write sub-folders).
  static void remove_tree(const std::string& dir) {
    if (DIR* listing = ::opendir(dir.c_str())) {
      for (const dirent* e = ::readdir(listing); e != nullptr; e = ::readdir(listing)) {
        const std::string name = e->d_name;
        if (name == "." || name == "..") continue;
        const std::string path = dir + "/" + name;
        if (::unlink(path.c_str()) != 0) remove_tree(path);
      }
      ::closedir(listing);
    }
    ::rmdir(dir.c_str());
  }

  bool ok() const { return !path_.empty(); }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

  // Writes exactly `bytes` (may hold zeros); false when the file cannot be written.
  bool write(const std::string& name, const std::string& bytes) const {
    std::FILE* f = std::fopen(file(name).c_str(), "wb");
    if (f == nullptr) return false;
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    return std::fclose(f) == 0 && ok;
  }

 private:
  std::string path_;
};

// A P5 file's bytes: the header as given, then `pixel_bytes` bytes of `value`.
inline std::string pgm_bytes(const std::string& header, std::size_t pixel_bytes, char value = 'x') {
  return header + std::string(pixel_bytes, value);
}

}  // namespace loom::test
