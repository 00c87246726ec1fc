// The fuzz targets' assertion: a broken contract of the parser under test
// prints what was expected and aborts, which libFuzzer reports as a crash
// and saves the input (docs/fuzzing.md, "Findings").
#pragma once
#include <cstdio>
#include <cstdlib>

#define LOOM_FUZZ_CHECK(condition, what)                                                   \
  do {                                                                                     \
    if (!(condition)) {                                                                    \
      std::fprintf(stderr, "fuzz contract broken at %s:%d: %s (%s)\n", __FILE__, __LINE__, \
                   what, #condition);                                                      \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)
