// `loom_sim frontal-eval` end to end on a small set (one seed, one clip per
// kind, procedural textures): the clips are rendered, replayed through the
// firmware app and scored, and every figure is computed. The figures'
// values are not checked: they are the detector's, which is being tuned
// (docs/frontal-validation.md).
#include <sys/stat.h>

#include <string>

#include <doctest/doctest.h>

#include "host_sim/app/frontal_eval_command.hpp"
#include "tests/support/emulation.hpp"
#include "tests/support/temp_folder.hpp"

using namespace loom::host;

namespace {
bool exists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}
}  // namespace

TEST_CASE("frontal-eval: one seed, one clip per kind, through the firmware app") {
  if (loom::test::under_emulation()) {
    MESSAGE("skipped under qemu: rendering and replaying the clips takes minutes emulated; the host and sanitizer "
            "builds run it");
    return;
  }
  loom::test::TempFolder tmp;
  REQUIRE(tmp.ok());
  FrontalEvalOptions options;
  options.seeds = 1;
  options.first_seed = 3;
  options.clips_per_kind = 1;
  options.out_dir = tmp.file("eval");
  options.set.textures_dir = "";  // procedural: the set works without ../shared
  FrontalEvalResult result;
  std::string error;
  REQUIRE_MESSAGE(run_frontal_eval(options, &result, nullptr, &error), error);
  REQUIRE(result.per_seed.size() == 1);
  REQUIRE(result.clips.size() == 1);
  CHECK(result.clips[0].size() == 3);
  const FrontalFigures& f = result.per_seed[0];
  CHECK(f.approaches == 1);
  CHECK(f.in_window + f.early + f.late + f.never == 1);
  CHECK(f.passing_clips == 1);
  CHECK(f.nonapproach_clips == 1);
  CHECK(f.passing_frames > 60);
  CHECK(f.nonapproach_frames > 40);
  CHECK(result.frames == f.passing_frames + f.nonapproach_frames + result.clips[0][0].frames);
  const FrontalSeedSummary& s = result.summary;
  CHECK(s.seeds == 1);
  CHECK(s.worst_in_window_seed == 3);
  for (double fraction : {s.in_window, s.early, s.missed}) {
    CHECK(fraction >= 0.0);
    CHECK(fraction <= 1.0);
  }
  CHECK(s.in_window + s.early + s.missed == doctest::Approx(1.0));
  CHECK(s.passing_per_1000 >= 0.0);
  CHECK(frontal_eval_line(s).rfind("frontal_eval seeds=1 approaches=1 in_window=", 0) == 0);
  const std::string seed_dir = options.out_dir + "/seed_3";
  CHECK(exists(seed_dir + "/clips.csv"));
  CHECK(exists(options.out_dir + "/frontal_eval.txt"));
  CHECK(exists(seed_dir + "/approach_00/truth.csv"));
  CHECK(exists(seed_dir + "/passing_00/replay/detections.csv"));
  CHECK_FALSE(exists(seed_dir + "/nonapproach_00/frame_1.pgm"));  // removed once scored
}
