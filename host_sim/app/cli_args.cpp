#include "host_sim/app/cli_args.hpp"

#include <cstdlib>
#include <cstring>

namespace loom::host {

bool CliArgs::has(const char* name) const {
  for (int i = first_; i < argc_; ++i)
    if (std::strcmp(argv_[i], name) == 0) return true;
  return false;
}

std::string CliArgs::get(const char* name, const char* fallback) const {
  for (int i = first_; i + 1 < argc_; ++i)
    if (std::strcmp(argv_[i], name) == 0) return argv_[i + 1];
  return fallback;
}

double CliArgs::get_double(const char* name, double fallback) const {
  const std::string s = get(name, "");
  if (s.empty()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return (end != nullptr && *end == '\0') ? v : fallback;
}

std::string CliArgs::first_unknown(const char* const* known) const {
  for (int i = first_; i < argc_; ++i) {
    if (std::strncmp(argv_[i], "--", 2) != 0) continue;
    bool found = false;
    for (const char* const* k = known; *k != nullptr; ++k)
      if (std::strcmp(argv_[i], *k) == 0) found = true;
    if (!found) return argv_[i];
  }
  return "";
}

}  // namespace loom::host
