// Tiny "--name value" argument reader for the host tools (host-only code:
// std::string is fine here, nothing of this runs in the flight path).
//
// Each command declares its options once, as a table of OptionSpec (name,
// kind, range, units, help), and calls CliArgs::check() before reading
// them: every "--x" must be declared (else "unknown option --x (did you
// mean --y?)"), a value option must have its value, a number must be the
// whole token, finite and in its range, an integer option takes no
// fraction; an option given twice is refused unless it is declared
// repeatable, and so are two options the table declares in conflict (one
// would silently win over the other). After a successful check(),
// get_double() and get_int() return checked values, so no conversion to an
// integer can overflow.
#pragma once
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

namespace loom::host {

enum class OptionKind { kFlag, kText, kReal, kInteger };

struct OptionSpec {
  const char* name;  // "--fps"
  OptionKind kind;
  double min;         // kReal, kInteger: the accepted closed range [min, max]
  double max;
  const char* units;  // "Hz", "px", "" (shown after the range)
  const char* help;   // what it sets, for messages
  // Options this one cannot be given with, separated by blanks ("" none);
  // declared on either side, checked both ways.
  const char* conflicts = "";
  bool repeatable = false;  // may be given more than once (read with get_all)
};

// A declared table (an array of OptionSpec), as passed to check().
struct OptionTable {
  const OptionSpec* specs;
  std::size_t count;
  template <std::size_t N>
  constexpr OptionTable(const OptionSpec (&table)[N]) : specs(table), count(N) {}  // NOLINT: implicit on purpose
};

// The table entry of a flag, a text, a real or an integer option.
constexpr OptionSpec flag_option(const char* name, const char* help) {
  return {name, OptionKind::kFlag, 0, 0, "", help};
}
constexpr OptionSpec text_option(const char* name, const char* help) {
  return {name, OptionKind::kText, 0, 0, "", help};
}
constexpr OptionSpec real_option(const char* name, double min, double max, const char* units, const char* help) {
  return {name, OptionKind::kReal, min, max, units, help};
}
constexpr OptionSpec int_option(const char* name, double min, double max, const char* units, const char* help) {
  return {name, OptionKind::kInteger, min, max, units, help};
}

// The same entry, in conflict with the options named in `others` (blank separated).
constexpr OptionSpec conflicting(OptionSpec spec, const char* others) {
  spec.conflicts = others;
  return spec;
}
// The same entry, which may be given more than once.
constexpr OptionSpec repeatable(OptionSpec spec) {
  spec.repeatable = true;
  return spec;
}

// "1 to 1000 Hz" for a number option, "" for the others.
std::string range_text(const OptionSpec& spec);

class CliArgs {
 public:
  CliArgs(int argc, char** argv, int first) : argc_(argc), argv_(argv), first_(first) {}
  bool has(const char* name) const;
  std::string get(const char* name, const char* fallback) const;
  double get_double(const char* name, double fallback) const;
  // The value of a checked kInteger option (its range bounds it to an int).
  int get_int(const char* name, int fallback) const;
  // Every value of a repeatable option, in command-line order.
  std::vector<std::string> get_all(const char* name) const;
  // The options given, "--name" or "--name value", in command-line order
  // (after a successful check(): a value never starts with "--").
  std::vector<std::string> given_options() const;
  // Every token after the command, as given (for a command with operands:
  // merge's shard folders).
  std::vector<std::string> words() const { return std::vector<std::string>(argv_ + first_, argv_ + argc_); }
  // "" when every argument is a declared option with a valid value, else
  // the first problem in the user's terms.
  std::string check(std::initializer_list<OptionTable> tables) const;
  // The same for the values of these tables' options only (others ignored):
  // for a shared table read by a helper, e.g. the detector options.
  std::string check_values(std::initializer_list<OptionTable> tables) const;

 private:
  // The problem with the value of argv_[i] (spec's option), "" when none.
  std::string value_problem(const OptionSpec& spec, int i) const;
  // An option of these tables given twice (not repeatable), or two in
  // conflict; "" when none.
  std::string usage_problem(std::initializer_list<OptionTable> tables) const;

  int argc_;
  char** argv_;
  int first_;
};

// Says "loom_sim COMMAND: why" on stderr (just "loom_sim: why" for an
// empty command) and answers `status`: how every command reports what
// stops it (2: its command line, 1: its run).
int command_error(const char* command, const std::string& why, int status);

// The textures a command renders with: --textures DIR (the commands that
// take it), else DATA/textures of --data DATA (default_data_dir when not
// given); "" (the seeded procedural patterns) when that folder is missing,
// said on stdout.
std::string textures_dir_of(const CliArgs& args, const std::string& default_data_dir);

}  // namespace loom::host
