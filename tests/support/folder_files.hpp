// Test support: the regular files under a folder (relative paths, sorted),
// a file's bytes, a folder copied, and a text's lines, for tests that
// compare what two runs wrote (tests/integration/test_shard_merge*.cpp).
#pragma once
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace loom::test {

inline void list_files_under(const std::string& root, const std::string& rel, std::vector<std::string>* out) {
  DIR* d = ::opendir((rel.empty() ? root : root + "/" + rel).c_str());
  if (d == nullptr) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string sub = rel.empty() ? name : rel + "/" + name;
    struct stat st {};
    if (::lstat((root + "/" + sub).c_str(), &st) != 0) continue;
    if (S_ISDIR(st.st_mode)) list_files_under(root, sub, out);
    else out->push_back(sub);
  }
  ::closedir(d);
}

// Every file under `root`, relative to it, sorted; empty when it does not exist.
inline std::vector<std::string> files_under(const std::string& root) {
  std::vector<std::string> files;
  list_files_under(root, "", &files);
  std::sort(files.begin(), files.end());
  return files;
}

inline bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

inline std::string file_bytes(const std::string& path) {
  std::string bytes;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return "<cannot open " + path + ">";
  char chunk[65536];
  for (std::size_t got; (got = std::fread(chunk, 1, sizeof chunk, f)) > 0;) bytes.append(chunk, got);
  std::fclose(f);
  return bytes;
}

inline bool write_bytes(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

// Copies every file under `from` to `to` (its folders made); false when one cannot be copied.
inline bool copy_folder(const std::string& from, const std::string& to) {
  ::mkdir(to.c_str(), 0755);
  for (const std::string& f : files_under(from)) {
    for (std::size_t slash = f.find('/'); slash != std::string::npos; slash = f.find('/', slash + 1))
      ::mkdir((to + "/" + f.substr(0, slash)).c_str(), 0755);
    if (!write_bytes(to + "/" + f, file_bytes(from + "/" + f))) return false;
  }
  return true;
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

}  // namespace loom::test
