// Test support: what a call prints on stdout, taken from file descriptor 1
// into a temporary file for its duration (the commands print their reports
// with printf), and restored after.
#pragma once
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <string>

namespace loom::test {

// The call's stdout; "<capture failed>" when it could not be redirected.
inline std::string stdout_of(const std::function<void()>& call) {
  std::fflush(stdout);
  std::FILE* sink = std::tmpfile();
  const int saved = ::dup(1);
  if (sink == nullptr || saved < 0 || ::dup2(::fileno(sink), 1) < 0) {
    if (sink != nullptr) std::fclose(sink);
    if (saved >= 0) ::close(saved);
    call();
    return "<capture failed>";
  }
  call();
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  std::string text;
  std::rewind(sink);
  char chunk[4096];
  for (std::size_t got; (got = std::fread(chunk, 1, sizeof chunk, sink)) > 0;) text.append(chunk, got);
  std::fclose(sink);
  return text;
}

}  // namespace loom::test
