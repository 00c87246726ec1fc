// The shard manifest and the checks of a shard set (host_sim/app/
// shard_manifest.hpp, shard_merge.hpp; docs/closed-loop.md, "Sharding and
// merging"): a folder's files recorded with their sizes and checksums; a
// truncated, changed, missing or added file refused, a damaged manifest
// refused; a set with a shard missing or given twice, or from another
// command, options, textures or N, refused, naming the folders.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <string>
#include <vector>

#include "host_sim/app/shard_manifest.hpp"
#include "host_sim/app/shard_merge.hpp"
#include "tests/support/folder_files.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using loom::host::ShardFolder;
using loom::host::ShardManifest;
using loom::test::TempFolder;

ShardManifest manifest_of(int k, int n) {
  ShardManifest m;
  m.command = "campaign";
  m.options = {"--flights 8", "--seed 7"};
  m.textures = "/data/textures";
  m.shard = {k, n};
  m.items = 8;
  m.host_jobs = 2;
  m.host_wall_s = {12.25};
  return m;
}

// A shard folder dir/<name> with two files and its manifest.
std::string make_shard(const TempFolder& root, const std::string& name, const ShardManifest& m) {
  const std::string dir = root.file(name);
  ::mkdir(dir.c_str(), 0755);
  ::mkdir((dir + "/sub").c_str(), 0755);
  REQUIRE(loom::test::write_bytes(dir + "/a.csv", "flight,x\n0,1\n"));
  REQUIRE(loom::test::write_bytes(dir + "/sub/b.txt", "hello shard\n"));
  std::string error;
  REQUIRE_MESSAGE(loom::host::write_shard_manifest(dir, m, &error), error);
  return dir;
}

std::string read_set(const std::vector<std::string>& dirs) {
  std::vector<ShardFolder> shards;
  std::string error;
  return loom::host::read_shard_set(dirs, &shards, &error) ? "" : error;
}

}  // namespace

TEST_CASE("shard manifest: written and read back, with every file's size and checksum") {
  TempFolder root;
  REQUIRE(root.ok());
  const std::string dir = make_shard(root, "s1", manifest_of(1, 2));
  ShardManifest back;
  std::string error;
  REQUIRE_MESSAGE(loom::host::read_shard_manifest(dir, &back, &error), error);
  CHECK(back.command == "campaign");
  CHECK(back.options == std::vector<std::string>{"--flights 8", "--seed 7"});
  CHECK(back.textures == "/data/textures");
  CHECK(back.shard.text() == "1/2");
  CHECK(back.items == 8);
  CHECK(back.host_jobs == 2);
  CHECK(back.host_wall_s == std::vector<double>{12.25});
  REQUIRE(back.files.size() == 2);
  CHECK(back.files[0].path == "a.csv");
  CHECK(back.files[0].bytes == 13);
  CHECK(back.files[0].checksum == loom::host::fnv1a_64("flight,x\n0,1\n"));
  CHECK(back.files[1].path == "sub/b.txt");
  CHECK(loom::host::verify_shard_files(dir, back, &error));
}

TEST_CASE("shard manifest: a truncated, changed, missing or added file is refused") {
  TempFolder root;
  REQUIRE(root.ok());
  const std::string dir = make_shard(root, "s1", manifest_of(1, 2));
  ShardManifest m;
  std::string error;
  REQUIRE(loom::host::read_shard_manifest(dir, &m, &error));
  const std::string a = dir + "/a.csv";
  const std::string original = loom::test::file_bytes(a);
  REQUIRE(loom::test::write_bytes(a, original.substr(0, original.size() - 3)));
  CHECK_FALSE(loom::host::verify_shard_files(dir, m, &error));
  CHECK(error.find("a.csv: 10 bytes, its manifest says 13 (truncated") != std::string::npos);
  REQUIRE(loom::test::write_bytes(a, "flight,x\n0,2\n"));  // the same size
  CHECK_FALSE(loom::host::verify_shard_files(dir, m, &error));
  CHECK(error.find("a.csv: changed since the run") != std::string::npos);
  REQUIRE(loom::test::write_bytes(a, original));
  CHECK(loom::host::verify_shard_files(dir, m, &error));
  REQUIRE(loom::test::write_bytes(dir + "/sub/extra.csv", "x\n"));
  CHECK_FALSE(loom::host::verify_shard_files(dir, m, &error));
  CHECK(error.find("sub/extra.csv: not in the folder's manifest") != std::string::npos);
  ::unlink((dir + "/sub/extra.csv").c_str());
  ::unlink(a.c_str());
  CHECK_FALSE(loom::host::verify_shard_files(dir, m, &error));
  CHECK(error.find("a.csv: missing") != std::string::npos);
}

TEST_CASE("shard manifest: a damaged, truncated or foreign manifest is refused") {
  TempFolder root;
  REQUIRE(root.ok());
  const std::string dir = make_shard(root, "s1", manifest_of(1, 2));
  const std::string path = dir + "/shard.manifest";
  const std::string good = loom::test::file_bytes(path);
  ShardManifest m;
  std::string error;
  std::string damaged = good;
  damaged[damaged.find("--seed 7") + 7] = '8';  // another seed, the checksum line kept
  REQUIRE(loom::test::write_bytes(path, damaged));
  CHECK_FALSE(loom::host::read_shard_manifest(dir, &m, &error));
  CHECK(error.find("damaged") != std::string::npos);
  REQUIRE(loom::test::write_bytes(path, good.substr(0, good.size() / 2)));
  CHECK_FALSE(loom::host::read_shard_manifest(dir, &m, &error));
  CHECK(error.find("truncated") != std::string::npos);
  REQUIRE(loom::test::write_bytes(path, good.substr(0, good.size() - 1)));  // the last newline lost
  CHECK_FALSE(loom::host::read_shard_manifest(dir, &m, &error));
  REQUIRE(loom::test::write_bytes(path, std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10)));
  CHECK_FALSE(loom::host::read_shard_manifest(dir, &m, &error));
  REQUIRE(loom::test::write_bytes(path, ""));
  CHECK_FALSE(loom::host::read_shard_manifest(dir, &m, &error));
  ::unlink(path.c_str());
  CHECK_FALSE(loom::host::read_shard_manifest(dir, &m, &error));
  CHECK(error.find("has no shard.manifest") != std::string::npos);
}

TEST_CASE("shard set: every shard of one run once; else refused naming the folders") {
  TempFolder root;
  REQUIRE(root.ok());
  const std::string s1 = make_shard(root, "s1", manifest_of(1, 3));
  const std::string s2 = make_shard(root, "s2", manifest_of(2, 3));
  const std::string s3 = make_shard(root, "s3", manifest_of(3, 3));
  CHECK(read_set({s3, s1, s2}).empty());  // any order
  CHECK(read_set({s1, s3}).find("shard 2/3 of the campaign run missing (2 of 3 given)") != std::string::npos);
  CHECK(read_set({s1}).find("shards 2/3, 3/3") != std::string::npos);
  CHECK(read_set({s1, s2, s2, s3}).find("both shard 2/3 (a shard given twice)") != std::string::npos);
  ShardManifest other = manifest_of(2, 3);
  other.options = {"--flights 8", "--seed 8"};
  const std::string seed8 = make_shard(root, "seed8", other);
  const std::string why = read_set({s1, seed8, s3});
  CHECK(why.find("not shards of one run") != std::string::npos);
  CHECK(why.find("--seed 7") != std::string::npos);
  CHECK(why.find("--seed 8") != std::string::npos);
  other = manifest_of(2, 3);
  other.command = "encounters";
  CHECK(read_set({s1, make_shard(root, "enc", other), s3}).find("command campaign against encounters") !=
        std::string::npos);
  other = manifest_of(2, 4);
  CHECK(read_set({s1, make_shard(root, "n4", other), s3}).find("another N") != std::string::npos);
  other = manifest_of(2, 3);
  other.textures = "";
  CHECK(read_set({s1, make_shard(root, "proc", other), s3}).find("against procedural") != std::string::npos);
  // A shard whose file was cut after its run: refused by the set's check too.
  REQUIRE(loom::test::write_bytes(s2 + "/a.csv", "flight,x\n"));
  CHECK(read_set({s1, s2, s3}).find("truncated or changed") != std::string::npos);
}

TEST_CASE("shard manifest: the options that choose the results, sorted; a shard's folder must be fresh") {
  const loom::host::StoredCommandLine line(
      "campaign", {"--seed 7", "--out OUT", "--jobs 2", "--exact-telemetry", "--shard 1/2", "--flights 8", "--data D"});
  CHECK(loom::host::result_options(line.args()) ==
        std::vector<std::string>{"--exact-telemetry", "--flights 8", "--seed 7"});
  TempFolder root;
  REQUIRE(root.ok());
  std::string error;
  CHECK(loom::host::shard_folder_fresh(root.file("new"), &error));
  CHECK(loom::host::shard_folder_fresh(root.path(), &error));  // empty
  REQUIRE(loom::test::write_bytes(root.file("old.csv"), "x\n"));
  CHECK_FALSE(loom::host::shard_folder_fresh(root.path(), &error));
  CHECK(error.find("is not empty (old.csv)") != std::string::npos);
}
