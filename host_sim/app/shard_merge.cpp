// See shard_merge.hpp.
#include "host_sim/app/shard_merge.hpp"

#include <algorithm>
#include <map>

#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/csv_fields.hpp"

namespace loom::host {
namespace {

// How manifest `b` differs from `a` as one run's shards; "" when it does not.
std::string run_difference(const ShardManifest& a, const ShardManifest& b) {
  if (a.command != b.command) return "command " + a.command + " against " + b.command;
  if (a.shard.count != b.shard.count)
    return "shard " + a.shard.text() + " against " + b.shard.text() + " (another N)";
  if (a.options != b.options) {
    // The options each gives that the other does not, "-" for none.
    const auto only_in = [](const std::vector<std::string>& x, const std::vector<std::string>& y) {
      std::string text;
      for (const std::string& o : x)
        if (std::find(y.begin(), y.end(), o) == y.end()) text += (text.empty() ? "" : " ") + o;
      return text.empty() ? std::string("-") : text;
    };
    return "other options (" + only_in(a.options, b.options) + " against " + only_in(b.options, a.options) + ")";
  }
  if (a.textures != b.textures)
    return "other textures (" + (a.textures.empty() ? std::string("procedural") : a.textures) + " against " +
           (b.textures.empty() ? std::string("procedural") : b.textures) + ")";
  if (a.items != b.items) return std::to_string(a.items) + " work items against " + std::to_string(b.items);
  return "";
}

}  // namespace

bool read_shard_set(const std::vector<std::string>& dirs, std::vector<ShardFolder>* shards, std::string* error) {
  shards->clear();
  if (dirs.empty()) return fail(error, "no shard folders given");
  for (const std::string& dir : dirs) {
    ShardFolder s;
    s.dir = dir;
    if (!read_shard_manifest(dir, &s.manifest, error)) return false;
    shards->push_back(std::move(s));
  }
  const ShardFolder& first = shards->front();
  for (const ShardFolder& s : *shards) {
    const std::string why = run_difference(first.manifest, s.manifest);
    if (!why.empty()) return fail(error, first.dir + " and " + s.dir + " are not shards of one run: " + why);
  }
  std::stable_sort(shards->begin(), shards->end(),
                   [](const ShardFolder& a, const ShardFolder& b) { return a.manifest.shard.index < b.manifest.shard.index; });
  for (std::size_t i = 1; i < shards->size(); ++i)
    if ((*shards)[i].manifest.shard.index == (*shards)[i - 1].manifest.shard.index)
      return fail(error, (*shards)[i - 1].dir + " and " + (*shards)[i].dir + " are both shard " +
                             (*shards)[i].manifest.shard.text() + " (a shard given twice)");
  const int n = first.manifest.shard.count;
  std::string missing;
  int missing_count = 0;
  for (int k = 1, at = 0; k <= n; ++k) {
    if (at < int(shards->size()) && (*shards)[std::size_t(at)].manifest.shard.index == k) {
      ++at;
      continue;
    }
    if (++missing_count <= 10) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(n);
  }
  if (missing_count > 0)
    return fail(error, "shard" + std::string(missing_count > 1 ? "s " : " ") + missing +
                           (missing_count > 10 ? " and " + std::to_string(missing_count - 10) + " more" : "") +
                           " of the " + first.manifest.command + " run missing (" + std::to_string(shards->size()) +
                           " of " + std::to_string(n) + " given)");
  for (const ShardFolder& s : *shards)
    if (!verify_shard_files(s.dir, s.manifest, error)) return false;
  return true;
}

std::vector<std::string> run_options(const std::vector<ShardFolder>& shards, const std::string& out_dir) {
  std::vector<std::string> options = shards.front().manifest.options;
  options.push_back("--out " + out_dir);
  return options;
}

std::vector<CsvShardPart> csv_parts(const std::vector<ShardFolder>& shards, const std::string& name) {
  std::vector<CsvShardPart> parts;
  for (const ShardFolder& s : shards) parts.push_back(CsvShardPart{s.dir + "/" + name, s.manifest.shard});
  return parts;
}

bool merge_indexed_csv(const std::vector<ShardFolder>& shards, const std::string& name, const std::string& out_dir,
                       std::string* error) {
  return merge_shard_csvs(csv_parts(shards, name), shards.front().manifest.items, first_field_item,
                          out_dir + "/" + name, error);
}

bool copy_shard_file(const std::string& shard_dir, const std::string& path, const std::string& out_dir,
                     std::string* error) {
  std::string bytes;
  const std::size_t slash = path.rfind('/');
  return read_text_file(shard_dir + "/" + path, &bytes, error) &&
         (slash == std::string::npos || make_folders(out_dir + "/" + path.substr(0, slash), error)) &&
         write_text_file(out_dir + "/" + path, bytes, error);
}

bool copy_unclaimed_files(const std::vector<ShardFolder>& shards, const std::function<bool(const std::string&)>& handled,
                          const std::string& out_dir, std::string* error) {
  std::map<std::string, const ShardFolder*> owner;
  for (const ShardFolder& s : shards)
    for (const ShardFile& f : s.manifest.files) {
      if (handled(f.path)) continue;
      const auto [it, fresh] = owner.emplace(f.path, &s);
      if (!fresh)
        return fail(error, it->second->dir + " and " + s.dir + " both wrote " + f.path +
                               " (each item's files are its own shard's)");
    }
  for (const auto& [path, s] : owner)
    if (!copy_shard_file(s->dir, path, out_dir, error)) return false;
  return true;
}

std::vector<double> longest_wall_s(const std::vector<ShardFolder>& shards) {
  std::vector<double> wall;
  for (const ShardFolder& s : shards) {
    const std::vector<double>& w = s.manifest.host_wall_s;
    if (wall.size() < w.size()) wall.resize(w.size(), 0.0);
    for (std::size_t i = 0; i < w.size(); ++i) wall[i] = std::max(wall[i], w[i]);
  }
  return wall;
}

int summed_jobs(const std::vector<ShardFolder>& shards) {
  int jobs = 0;
  for (const ShardFolder& s : shards) jobs += s.manifest.host_jobs;
  return jobs;
}

std::string merge_note(const std::vector<ShardFolder>& shards, const std::string& host_figures) {
  return "merged by loom_sim merge from " + std::to_string(shards.size()) +
         " shards (docs/closed-loop.md, \"Sharding and merging\"): every figure is the run's but the host's "
         "timings, here the shards' hosts' (" + host_figures + "); the wall time is the longest shard's, jobs the "
         "shards' sum";
}

}  // namespace loom::host
