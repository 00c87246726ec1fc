// Tiny "--name value" argument reader for the host tools (host-only code:
// std::string is fine here, nothing of this runs in the flight path).
#pragma once
#include <string>

namespace loom::host {

class CliArgs {
 public:
  CliArgs(int argc, char** argv, int first) : argc_(argc), argv_(argv), first_(first) {}
  bool has(const char* name) const;
  std::string get(const char* name, const char* fallback) const;
  double get_double(const char* name, double fallback) const;
  // Name of the first "--x" not in `known` (a null-terminated list), or "" when all are known.
  std::string first_unknown(const char* const* known) const;

 private:
  int argc_;
  char** argv_;
  int first_;
};

}  // namespace loom::host
