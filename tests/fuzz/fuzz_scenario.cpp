// Fuzz target: the scenario parser (host_sim/flight/scenario.hpp
// parse_scenario; docs/scenario-format.md). Input: bytes 0-3 the seed that
// draws ranges and choices (little endian), the rest the scenario text.
// Contract checked (the header's own promises):
//   - a refusal has a "line N: reason" text and leaves *out unchanged;
//   - describe() of an accepted scenario parses, with the same seed, to
//     the same Scenario (operator==, doubles exact), and describing that
//     again gives the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "host_sim/flight/scenario.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const std::uint32_t seed = std::uint32_t{data[0]} | (std::uint32_t{data[1]} << 8) |
                             (std::uint32_t{data[2]} << 16) | (std::uint32_t{data[3]} << 24);
  const std::string text(reinterpret_cast<const char*>(data) + 4, size - 4);

  const loom::host::Scenario untouched;
  loom::host::Scenario scenario;
  std::string error;
  if (!loom::host::parse_scenario(text, seed, &scenario, &error)) {
    LOOM_FUZZ_CHECK(error.rfind("line ", 0) == 0 && error.find(": ") != std::string::npos,
                    "a refusal says \"line N: reason\"");
    LOOM_FUZZ_CHECK(scenario == untouched, "a refusal leaves *out unchanged");
    return 0;
  }
  const std::string described = loom::host::describe(scenario);
  loom::host::Scenario again;
  std::string again_error;
  LOOM_FUZZ_CHECK(loom::host::parse_scenario(described, seed, &again, &again_error),
                  "describe() of an accepted scenario parses");
  LOOM_FUZZ_CHECK(again == scenario, "describe() parses to the same scenario");
  LOOM_FUZZ_CHECK(loom::host::describe(again) == described, "describe() is stable");
  return 0;
}
