// See shard_manifest.hpp.
#include "host_sim/app/shard_manifest.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <set>

#include "host_sim/app/shard_values.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/csv_fields.hpp"

namespace loom::host {
namespace {

constexpr const char* kMagic = "loom_sim_shard_manifest";
constexpr long long kFormat = 1;

// Every entry under dir/rel, recursively: regular files into *files, and
// false naming anything else but a folder (a link, a FIFO: no run writes one).
bool list_files(const std::string& dir, const std::string& rel, std::vector<std::string>* files, std::string* error) {
  const std::string here = rel.empty() ? dir : dir + "/" + rel;
  DIR* d = ::opendir(here.c_str());
  if (d == nullptr) return fail(error, "cannot list " + here + ": " + std::strerror(errno));
  bool ok = true;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string sub = rel.empty() ? name : rel + "/" + name;
    struct stat st {};
    if (::lstat((dir + "/" + sub).c_str(), &st) != 0) {
      ok = fail(error, "cannot stat " + dir + "/" + sub + ": " + std::strerror(errno));
    } else if (S_ISDIR(st.st_mode)) {
      ok = list_files(dir, sub, files, error);
    } else if (S_ISREG(st.st_mode)) {
      files->push_back(sub);
    } else {
      ok = fail(error, dir + "/" + sub + " is not a regular file or a folder");
    }
    if (!ok) break;
  }
  ::closedir(d);
  std::sort(files->begin(), files->end());
  return ok;
}

// The folder's files but the manifest, each with its size and checksum.
bool describe_files(const std::string& dir, std::vector<ShardFile>* out, std::string* error) {
  std::vector<std::string> paths;
  if (!list_files(dir, "", &paths, error)) return false;
  out->clear();
  for (const std::string& p : paths) {
    if (p == kShardManifestName) continue;
    std::string bytes;
    if (!read_text_file(dir + "/" + p, &bytes, error)) return false;
    out->push_back(ShardFile{p, static_cast<long long>(bytes.size()), fnv1a_64(bytes)});
  }
  return true;
}

std::string hex64(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

bool parse_hex64(const std::string& text, std::uint64_t* v) {
  if (text.size() != 16) return false;
  *v = 0;
  for (char c : text) {
    const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (d < 0) return false;
    *v = (*v << 4) | std::uint64_t(d);
  }
  return true;
}

// "file BYTES CHECKSUM PATH" (the path last: it may hold blanks).
bool parse_file_line(const std::string& value, ShardFile* f) {
  const std::size_t a = value.find(' ');
  const std::size_t b = a == std::string::npos ? a : value.find(' ', a + 1);
  if (b == std::string::npos || b + 1 >= value.size()) return false;
  return read_integer(value.substr(0, a), &f->bytes) && f->bytes >= 0 &&
         parse_hex64(value.substr(a + 1, b - a - 1), &f->checksum) && !(f->path = value.substr(b + 1)).empty();
}

}  // namespace

std::uint64_t fnv1a_64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::vector<std::string> result_options(const CliArgs& args) {
  std::vector<std::string> kept;
  for (const std::string& o : args.given_options()) {
    const std::string name = o.substr(0, o.find(' '));
    if (std::find(kHostOnlyOptions.begin(), kHostOnlyOptions.end(), name) == kHostOnlyOptions.end())
      kept.push_back(o);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

bool shard_folder_fresh(const std::string& dir, std::string* error) {
  std::vector<std::string> files;
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) return true;  // created by the run
  if (!list_files(dir, "", &files, error)) return false;
  if (files.empty()) return true;
  return fail(error, "the output folder " + dir + " is not empty (" + files.front() +
                         "): a shard's folder holds only what its run writes, since merge takes all of it; "
                         "give a new folder or empty this one");
}

bool write_shard_manifest(const std::string& dir, ShardManifest m, std::string* error) {
  if (!describe_files(dir, &m.files, error)) return false;
  ValueWriter w;
  w.integer(kMagic, kFormat);
  bool ok = w.text("command", m.command);
  for (const std::string& o : m.options) ok = ok && w.text("option", o);
  ok = ok && w.text("textures", m.textures) && w.text("shard", m.shard.text());
  w.integer("items", m.items);
  w.integer("host_jobs", m.host_jobs);
  w.reals("host_wall_s", m.host_wall_s);
  for (const ShardFile& f : m.files)
    ok = ok && w.text("file", std::to_string(f.bytes) + " " + hex64(f.checksum) + " " + f.path);
  if (!ok) return fail(error, dir + ": a name or an option holds a newline; it cannot be recorded in the manifest");
  const std::string body = w.str();
  return write_text_file(dir + "/" + kShardManifestName, body + "end " + hex64(fnv1a_64(body)) + "\n", error);
}

bool read_shard_manifest(const std::string& dir, ShardManifest* m, std::string* error) {
  const std::string path = dir + "/" + kShardManifestName;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return fail(error, dir + " has no " + kShardManifestName + ": not the output of a loom_sim run with --shard");
  std::string text;
  if (!read_text_file(path, &text, error, std::size_t(1) << 28)) return false;
  // The last line, "end CHECKSUM", proves the lines before it whole.
  const std::size_t last = text.size() >= 2 ? text.rfind('\n', text.size() - 2) : std::string::npos;
  const std::string body = last == std::string::npos ? "" : text.substr(0, last + 1);
  const std::string end = last == std::string::npos ? text : text.substr(last + 1);
  std::uint64_t sum = 0;
  if (end.size() != 21 || end.compare(0, 4, "end ") != 0 || end.back() != '\n' ||
      !parse_hex64(end.substr(4, 16), &sum))
    return fail(error, path + ": truncated or damaged (no 'end' line with its checksum last)");
  if (sum != fnv1a_64(body)) return fail(error, path + ": damaged (its checksum does not match its lines)");
  ValueReader r;
  long long format = 0;
  if (!r.parse(body, path, error) || !r.integer(kMagic, &format, error)) return false;
  if (format != kFormat)
    return r.refuse("format " + std::to_string(format) + ", this loom_sim reads format " + std::to_string(kFormat),
                    error);
  std::string shard;
  if (!r.text("command", &m->command, error) || !r.text("textures", &m->textures, error) ||
      !r.text("shard", &shard, error) || !r.integer("items", &m->items, error) ||
      !r.bounded("host_jobs", 1, 1 << 20, &m->host_jobs, error) || !r.reals("host_wall_s", &m->host_wall_s, error))
    return false;
  const std::string bad_shard = parse_shard_spec(shard, &m->shard);
  if (!bad_shard.empty()) return r.refuse(bad_shard, error);
  if (m->items < 0) return r.refuse("negative 'items'", error);
  m->options = r.all("option");
  m->files.clear();
  for (const std::string& value : r.all("file")) {
    ShardFile f;
    if (!parse_file_line(value, &f)) return r.refuse("a 'file' line is not BYTES CHECKSUM PATH: " + value, error);
    m->files.push_back(f);
  }
  return true;
}

bool verify_shard_files(const std::string& dir, const ShardManifest& m, std::string* error) {
  std::vector<ShardFile> found;  // sorted by path
  if (!describe_files(dir, &found, error)) return false;
  const auto by_path = [](const ShardFile& f, const std::string& p) { return f.path < p; };
  std::set<std::string> listed;
  for (const ShardFile& l : m.files) {
    listed.insert(l.path);
    const auto it = std::lower_bound(found.begin(), found.end(), l.path, by_path);
    if (it == found.end() || it->path != l.path)
      return fail(error, dir + "/" + l.path + ": missing (its manifest lists it)");
    if (it->bytes != l.bytes)
      return fail(error, dir + "/" + l.path + ": " + std::to_string(it->bytes) + " bytes, its manifest says " +
                             std::to_string(l.bytes) + " (truncated or changed since the run)");
    if (it->checksum != l.checksum)
      return fail(error, dir + "/" + l.path + ": changed since the run (its checksum is not the manifest's)");
  }
  for (const ShardFile& f : found)
    if (listed.count(f.path) == 0)
      return fail(error, dir + "/" + f.path + ": not in the folder's manifest (added after the run)");
  return true;
}

StoredCommandLine::StoredCommandLine(const std::string& command, const std::vector<std::string>& options) {
  words_ = {"loom_sim", command};
  for (const std::string& o : options) {
    const std::size_t blank = o.find(' ');
    words_.push_back(o.substr(0, blank));
    if (blank != std::string::npos) words_.push_back(o.substr(blank + 1));
  }
  for (std::string& w : words_) pointers_.push_back(w.data());
}

}  // namespace loom::host
