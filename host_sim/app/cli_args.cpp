#include "host_sim/app/cli_args.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/decimal_number.hpp"
#include "core/edit_distance.hpp"

namespace loom::host {

namespace {

bool is_option(const char* token) { return std::strncmp(token, "--", 2) == 0; }

// A decimal number as the whole token, finite ("1e999", "nan", "inf", "0x10", " 5" are not).
bool parse_number(const char* s, double* out) { return parse_decimal(s, out) == DecimalParse::kOk; }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Options renamed: the old name is refused with the new one named (one
// name for one quantity: the diagonal field of view is fov_diag_deg in the
// scenario files and in loom_flight too).
struct RenamedOption {
  const char* old_name;
  const char* new_name;
  const char* what;
};
constexpr RenamedOption kRenamedOptions[] = {
    {"--camera-fov-deg", "--camera-fov-diag-deg", "the diagonal field of view of the camera, in degrees"},
};

// The declared option named `token` in these tables, null when none.
const OptionSpec* find_spec(std::initializer_list<OptionTable> tables, const char* token) {
  for (const OptionTable& table : tables)
    for (std::size_t k = 0; k < table.count; ++k)
      if (std::strcmp(token, table.specs[k].name) == 0) return &table.specs[k];
  return nullptr;
}

std::string takes(const OptionSpec& s) {
  std::string text = std::string(s.name) + " takes ";
  if (s.kind == OptionKind::kInteger) text += "a whole number ";
  return text + range_text(s) + " (" + s.help + ")";
}

}  // namespace

std::string range_text(const OptionSpec& spec) {
  if (spec.kind != OptionKind::kReal && spec.kind != OptionKind::kInteger) return "";
  std::string text = number_text(spec.min) + " to " + number_text(spec.max);
  if (spec.units[0] != '\0') text += std::string(" ") + spec.units;
  return text;
}

int command_error(const char* command, const std::string& why, int status) {
  std::fprintf(stderr, "loom_sim%s%s: %s\n", command[0] != '\0' ? " " : "", command, why.c_str());
  return status;
}

std::string textures_dir_of(const CliArgs& args, const std::string& default_data_dir) {
  const std::string data_dir = args.get("--data", default_data_dir.c_str());
  std::string textures = args.get("--textures", data_dir.empty() ? "" : (data_dir + "/textures").c_str());
  struct stat info {};
  if (!textures.empty() && (::stat(textures.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))) {
    std::printf("textures: %s not found, procedural textures instead\n", textures.c_str());
    textures.clear();
  }
  return textures;
}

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

std::vector<std::string> CliArgs::get_all(const char* name) const {
  std::vector<std::string> values;
  for (int i = first_; i + 1 < argc_; ++i)
    if (std::strcmp(argv_[i], name) == 0) values.emplace_back(argv_[++i]);
  return values;
}

std::vector<std::string> CliArgs::given_options() const {
  std::vector<std::string> given;
  for (int i = first_; i < argc_; ++i) {
    if (!is_option(argv_[i])) continue;
    given.emplace_back(argv_[i]);
    if (i + 1 < argc_ && !is_option(argv_[i + 1])) given.back() += std::string(" ") + argv_[++i];
  }
  return given;
}

double CliArgs::get_double(const char* name, double fallback) const {
  const std::string s = get(name, "");
  double v = 0.0;
  return parse_number(s.c_str(), &v) ? v : fallback;
}

int CliArgs::get_int(const char* name, int fallback) const {
  const double v = get_double(name, fallback);
  // check() bounded it; the guard keeps an unchecked call defined.
  return (v >= -2147483648.0 && v <= 2147483647.0) ? static_cast<int>(v) : fallback;
}

std::string CliArgs::check(std::initializer_list<OptionTable> tables) const {
  for (int i = first_; i < argc_; ++i) {
    const char* token = argv_[i];
    if (!is_option(token)) return std::string("unexpected argument '") + token + "'";
    const OptionSpec* spec = find_spec(tables, token);
    for (const RenamedOption& r : kRenamedOptions)
      if (spec == nullptr && std::strcmp(token, r.old_name) == 0)
        return std::string(token) + " is now " + r.new_name + " (" + r.what + "); give " + r.new_name + " D";
    if (spec == nullptr) {
      const char* nearest = nullptr;
      int nearest_distance = 0;
      for (const OptionTable& table : tables)
        for (std::size_t k = 0; k < table.count; ++k) {
          const int d = edit_distance(token, table.specs[k].name);
          if (nearest == nullptr || d < nearest_distance) nearest = table.specs[k].name, nearest_distance = d;
        }
      const std::string hint = nearest != nullptr ? std::string(" (did you mean ") + nearest + "?)" : "";
      return std::string("unknown option ") + token + hint;
    }
    const std::string problem = value_problem(*spec, i);
    if (!problem.empty()) return problem;
    if (spec->kind != OptionKind::kFlag) ++i;
  }
  return usage_problem(tables);
}

std::string CliArgs::check_values(std::initializer_list<OptionTable> tables) const {
  for (int i = first_; i < argc_; ++i) {
    const OptionSpec* spec = find_spec(tables, argv_[i]);
    const std::string problem = spec != nullptr ? value_problem(*spec, i) : "";
    if (!problem.empty()) return problem;
  }
  return usage_problem(tables);
}

std::string CliArgs::usage_problem(std::initializer_list<OptionTable> tables) const {
  // The options given, each with where it first stood; values are skipped.
  struct Given {
    const OptionSpec* spec;
    int at;
  };
  std::vector<Given> given;
  const auto find = [&](const char* name) -> const Given* {
    for (const Given& g : given)
      if (std::strcmp(g.spec->name, name) == 0) return &g;
    return nullptr;
  };
  const auto shown = [&](const OptionSpec& spec, int at) {
    return spec.kind == OptionKind::kFlag || at + 1 >= argc_ ? std::string(spec.name)
                                                             : std::string(spec.name) + " " + argv_[at + 1];
  };
  for (int i = first_; i < argc_; ++i) {
    const OptionSpec* spec = find_spec(tables, argv_[i]);
    if (spec == nullptr) continue;
    if (const Given* earlier = find(spec->name)) {
      if (!spec->repeatable)
        return std::string(spec->name) + " given twice (" + shown(*spec, earlier->at) + ", then " + shown(*spec, i) +
               "); give it once (" + spec->help + ")";
    } else {
      given.push_back(Given{spec, i});
    }
    if (spec->kind != OptionKind::kFlag) ++i;
  }
  for (const Given& g : given) {
    const char* p = g.spec->conflicts;
    while (*p != '\0') {
      while (*p == ' ') ++p;
      const char* end = p;
      while (*end != '\0' && *end != ' ') ++end;
      const std::string other(p, static_cast<std::size_t>(end - p));
      p = end;
      if (other.empty()) continue;
      if (const Given* o = find(other.c_str()))
        return std::string(g.spec->name) + " and " + o->spec->name + " cannot be given together (" + g.spec->name +
               ": " + g.spec->help + "; " + o->spec->name + ": " + o->spec->help + ")";
    }
  }
  return "";
}

std::string CliArgs::value_problem(const OptionSpec& spec, int i) const {
  if (spec.kind == OptionKind::kFlag) return "";
  const char* token = argv_[i];
  if (i + 1 >= argc_ || is_option(argv_[i + 1]))
    return std::string(token) + " needs a value; " + (spec.kind == OptionKind::kText ? spec.help : takes(spec));
  if (spec.kind == OptionKind::kText) return "";
  const char* value = argv_[i + 1];
  double v = 0.0;
  const std::string given = std::string(token) + " " + value + ": ";
  if (!parse_number(value, &v)) return given + "not a number; " + takes(spec);
  if (spec.kind == OptionKind::kInteger && v != std::floor(v)) return given + "not a whole number; " + takes(spec);
  if (!(v >= spec.min && v <= spec.max)) return given + "out of range; " + takes(spec);
  return "";
}

}  // namespace loom::host
