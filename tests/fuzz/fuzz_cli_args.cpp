// Fuzz target: loom_sim's command-line check (host_sim/app/cli_args.hpp
// CliArgs::check and check_values). The input split at NUL bytes is argv
// after "loom_sim fuzz" (at most kMaxArgs words); byte 0 picks loom_sim's
// tables (host_sim/app/main_options.hpp, detector_options.hpp): replay's
// (its own and the detector options), the demo's (a 32-bit seed),
// bench's, or the detector options alone.
// Contract checked:
//   - a refusal names one of the words given;
//   - after check() accepts, check_values() accepts too, and every
//     declared number read back (get_double) is finite and in its range;
//     an integer option is whole and, when its range fits an int,
//     get_int() gives the same value.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/detector_options.hpp"
#include "host_sim/app/main_options.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using loom::host::OptionKind;
using loom::host::OptionSpec;
using loom::host::OptionTable;

constexpr std::size_t kMaxArgs = 64;

void check_accepted(const loom::host::CliArgs& args, const OptionTable& table) {
  for (std::size_t k = 0; k < table.count; ++k) {
    const OptionSpec& spec = table.specs[k];
    if (spec.kind != OptionKind::kReal && spec.kind != OptionKind::kInteger) continue;
    if (!args.has(spec.name)) continue;
    const double v = args.get_double(spec.name, NAN);
    LOOM_FUZZ_CHECK(std::isfinite(v), "an accepted number reads back finite");
    LOOM_FUZZ_CHECK(v >= spec.min && v <= spec.max, "an accepted number reads back in its range");
    if (spec.kind == OptionKind::kInteger) {
      LOOM_FUZZ_CHECK(v == std::floor(v), "an accepted integer reads back whole");
      if (spec.min >= -2147483648.0 && spec.max <= 2147483647.0)
        LOOM_FUZZ_CHECK(args.get_int(spec.name, -1) == static_cast<int>(v), "get_int() gives the checked value");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int tables = data[0] % 4;
  std::vector<std::string> words{"loom_sim", "fuzz"};
  std::string word;
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
      if (words.size() >= kMaxArgs) break;
    } else {
      word += static_cast<char>(data[i]);
    }
  }
  if (!word.empty() && words.size() < kMaxArgs) words.push_back(word);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const loom::host::CliArgs args(static_cast<int>(words.size()), argv.data(), 2);

  namespace h = loom::host;
  const std::initializer_list<OptionTable> choices[] = {
      {h::kReplayOptions, h::kDetectorOptions}, {h::kDemoOptions}, {h::kBenchOptions}, {h::kDetectorOptions}};
  const std::initializer_list<OptionTable>& chosen = choices[tables];
  const std::string problem = args.check(chosen);
  if (!problem.empty()) {
    bool names_a_word = false;
    for (std::size_t i = 2; i < words.size() && !names_a_word; ++i)
      names_a_word = problem.find(words[i]) != std::string::npos;
    LOOM_FUZZ_CHECK(names_a_word, "a refusal names one of the words given");
    return 0;
  }
  LOOM_FUZZ_CHECK(args.check_values(chosen).empty(), "check_values() agrees with check()");
  for (const OptionTable& table : chosen) check_accepted(args, table);
  return 0;
}
