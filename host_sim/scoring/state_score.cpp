// See state_score.hpp.
#include "host_sim/scoring/state_score.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <tuple>

#include "host_sim/scoring/chi_square.hpp"
#include "host_sim/scoring/quantile.hpp"

namespace loom::host {
namespace {

// A seed's bin with fewer samples takes no part in the worst-seed row.
constexpr std::size_t kMinBinSamplesForWorst = 20;
// The consistency bands' confidence (two-sided) and the per-sample quantile.
constexpr double kBandConfidence = 0.95;
constexpr double kSampleQuantile = 0.95;
constexpr double kStateDof = 3.0;  // relative position, velocity, box (u, v, s): 3 each

struct Bin {
  const char* name;
  double lo_m, hi_m;
};
constexpr Bin kBins[] = {{"<5 m", 0.0, 5.0},     {"5-10 m", 5.0, 10.0}, {"10-20 m", 10.0, 20.0},
                         {">20 m", 20.0, 1e30}, {"any", 0.0, 1e30}};
constexpr int kBinCount = static_cast<int>(sizeof kBins / sizeof kBins[0]);

struct BinStats {
  std::size_t n = 0;
  double range_med_m = NAN, range_p90_m = NAN, rel_med = NAN, rel_p90 = NAN, vel_med_mps = NAN, vel_p90_mps = NAN;
  double within_2sigma = NAN;
};

BinStats stats_of(const std::vector<const StateSample*>& samples) {
  BinStats s;
  s.n = samples.size();
  if (samples.empty()) return s;
  std::vector<double> range, rel, vel;
  std::size_t inside = 0;
  for (const StateSample* x : samples) {
    const double e = std::fabs(x->range_m - x->true_range_m);
    range.push_back(e);
    rel.push_back(e / x->true_range_m);
    vel.push_back(x->velocity_error_mps);
    if (e <= 2.0 * x->range_std_m) ++inside;
  }
  s.range_med_m = quantile_of(range, 0.5);
  s.range_p90_m = quantile_of(range, 0.9);
  s.rel_med = quantile_of(rel, 0.5);
  s.rel_p90 = quantile_of(rel, 0.9);
  s.vel_med_mps = quantile_of(vel, 0.5);
  s.vel_p90_mps = quantile_of(vel, 0.9);
  s.within_2sigma = static_cast<double>(inside) / static_cast<double>(samples.size());
  return s;
}

void append_row(std::string* text, const char* who, const char* bin, const BinStats& s) {
  if (s.n == 0) {
    append_format(text, "%-8s %-8s %6zu      -      -      -      -      -      -      -\n", who, bin, s.n);
    return;
  }
  append_format(text, "%-8s %-8s %6zu %6.2f %6.2f %5.0f%% %5.0f%% %6.2f %6.2f %5.0f%%\n", who, bin, s.n, s.range_med_m,
         s.range_p90_m, 100.0 * s.rel_med, 100.0 * s.rel_p90, s.vel_med_mps, s.vel_p90_mps, 100.0 * s.within_2sigma);
}

void take_worst(const BinStats& s, BinStats* w, bool* any) {
  if (!*any) {
    *w = s;
    *any = true;
    return;
  }
  w->n = std::min(w->n, s.n);
  w->range_med_m = std::max(w->range_med_m, s.range_med_m);
  w->range_p90_m = std::max(w->range_p90_m, s.range_p90_m);
  w->rel_med = std::max(w->rel_med, s.rel_med);
  w->rel_p90 = std::max(w->rel_p90, s.rel_p90);
  w->vel_med_mps = std::max(w->vel_med_mps, s.vel_med_mps);
  w->vel_p90_mps = std::max(w->vel_p90_mps, s.vel_p90_mps);
  w->within_2sigma = std::min(w->within_2sigma, s.within_2sigma);
}

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// One value per track: the mean of `value` over the track's settled samples where it is defined.
template <typename Value>
std::vector<double> per_track_means(const std::vector<const StateSample*>& samples, Value value) {
  std::map<std::tuple<int, int, std::uint32_t>, std::vector<double>> tracks;
  for (const StateSample* s : samples) {
    const double v = value(*s);
    if (std::isfinite(v)) tracks[{s->seed, s->sequence, s->track_id}].push_back(v);
  }
  std::vector<double> means;
  for (const auto& t : tracks) means.push_back(mean_of(t.second));
  return means;
}

// The track's last settled sample with a defined value (the snapshot check).
std::vector<double> per_track_last(const std::vector<const StateSample*>& samples) {
  std::map<std::tuple<int, int, std::uint32_t>, const StateSample*> last;
  for (const StateSample* s : samples) {
    if (!std::isfinite(s->nees_position)) continue;
    const StateSample*& l = last[{s->seed, s->sequence, s->track_id}];
    if (l == nullptr || s->frame > l->frame) l = s;
  }
  std::vector<double> values;
  for (const auto& t : last) values.push_back(t.second->nees_position);
  return values;
}

struct Consistency {
  int k = 0;
  double mean = NAN;
  ChiSquareBand band{NAN, NAN};
};

Consistency consistency_of(const std::vector<double>& per_track) {
  Consistency c;
  c.k = static_cast<int>(per_track.size());
  if (c.k == 0) return c;
  c.mean = mean_of(per_track);
  c.band = mean_chi_square_band(c.k, kStateDof, kBandConfidence);
  return c;
}

std::string cell(const Consistency& c) {
  char text[96];
  if (c.k == 0) return "      -  (no tracks)       ";
  std::snprintf(text, sizeof text, "%7.2f [%5.2f, %5.2f] %-3s", c.mean, c.band.low, c.band.high,
                c.band.contains(c.mean) ? "in" : "OUT");
  return text;
}

struct Moments {
  std::size_t n = 0;
  double mean = NAN, std = NAN, bias_std = NAN, white_std = NAN, wander_per_sqrt_s = NAN;
};

// Frames apart for the slow wander, and their time at 30 Hz.
constexpr int kWanderFrames = 15;
constexpr double kWanderSpan_s = 0.5;

double std_of(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean_of(v);
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

template <typename Value>
Moments moments_of(const std::vector<const StateSample*>& samples, Value value) {
  Moments m;
  std::vector<double> v;
  std::map<std::tuple<int, int, std::uint32_t>, std::map<int, double>> tracks;
  for (const StateSample* s : samples) {
    const double x = value(*s);
    if (!std::isfinite(x)) continue;
    v.push_back(x);
    tracks[{s->seed, s->sequence, s->track_id}][s->frame] = x;
  }
  m.n = v.size();
  if (v.size() < 2) return m;
  m.mean = mean_of(v);
  m.std = std_of(v);
  std::vector<double> means, step, wander;
  for (const auto& t : tracks) {
    std::vector<double> own;
    for (const auto& f : t.second) {
      own.push_back(f.second);
      const auto next = t.second.find(f.first + 1);
      if (next != t.second.end()) step.push_back(next->second - f.second);
      const auto later = t.second.find(f.first + kWanderFrames);
      if (later != t.second.end()) wander.push_back(later->second - f.second);
    }
    means.push_back(mean_of(own));
  }
  m.bias_std = std_of(means);
  m.white_std = std_of(step) / std::sqrt(2.0);
  m.wander_per_sqrt_s = std_of(wander) / std::sqrt(kWanderSpan_s);
  return m;
}

std::vector<const StateSample*> select(const std::vector<StateSample>& samples, int seed, bool except_seed,
                                       double min_age_s) {
  std::vector<const StateSample*> out;
  for (const StateSample& s : samples) {
    if (s.age_s < min_age_s) continue;
    if (seed >= 0 && (except_seed ? s.seed == seed : s.seed != seed)) continue;
    out.push_back(&s);
  }
  return out;
}

}  // namespace

void append_format(std::string* text, const char* format, ...) {
  char line[768];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  *text += line;
}

std::string range_table(const std::vector<StateSample>& samples, const std::vector<int>& seeds, double min_age_s,
                        bool observable_only) {
  std::string text;
  append_format(&text, "%-8s %-8s %6s %6s %6s %6s %6s %6s %6s %6s\n", "seed", "range", "n", "med_m", "p90_m", "med%",
         "p90%", "vel_med", "vel_p90", "in2sig");
  BinStats worst[kBinCount];
  bool any[kBinCount] = {};
  auto pick = [&](int seed, int bin) {
    std::vector<const StateSample*> out;
    for (const StateSample& s : samples) {
      if ((seed >= 0 && s.seed != seed) || s.age_s < min_age_s || (observable_only && !s.range_observable)) continue;
      if (s.true_range_m >= kBins[bin].lo_m && s.true_range_m < kBins[bin].hi_m) out.push_back(&s);
    }
    return out;
  };
  for (int seed : seeds) {
    char who[16];
    std::snprintf(who, sizeof who, "%d", seed);
    for (int b = 0; b < kBinCount; ++b) {
      const BinStats s = stats_of(pick(seed, b));
      append_row(&text, who, kBins[b].name, s);
      if (s.n >= kMinBinSamplesForWorst) take_worst(s, &worst[b], &any[b]);
    }
  }
  for (int b = 0; b < kBinCount; ++b) append_row(&text, "all", kBins[b].name, stats_of(pick(-1, b)));
  for (int b = 0; b < kBinCount; ++b) append_row(&text, "worst", kBins[b].name, any[b] ? worst[b] : BinStats{});
  return text;
}

std::string consistency_table(const std::vector<StateSample>& samples, const std::vector<int>& seeds) {
  std::string text;
  const double q95 = chi_square_quantile(kSampleQuantile, kStateDof);
  append_format(&text, "%-6s %4s %-29s %-29s %-29s %-29s %7s %7s\n", "seed", "K", "NEES_pos [95% band]", "NEES_vel [95% band]",
         "NIS_box [95% band]", "NEES_pos last frame", "pos<q95", "nis<q95");
  int inside = 0, counted = 0;
  auto row = [&](const char* who, int seed) {
    const std::vector<const StateSample*> settled = select(samples, seed, false, kSettledAge_s);
    const Consistency pos = consistency_of(per_track_means(settled, [](const StateSample& s) { return s.nees_position; }));
    const Consistency vel = consistency_of(per_track_means(settled, [](const StateSample& s) { return s.nees_velocity; }));
    const Consistency nis = consistency_of(
        per_track_means(settled, [](const StateSample& s) { return s.box_nis >= 0.0 ? s.box_nis : NAN; }));
    const Consistency last = consistency_of(per_track_last(settled));
    std::size_t n_pos = 0, in_pos = 0, n_nis = 0, in_nis = 0;
    for (const StateSample* s : settled) {
      if (std::isfinite(s->nees_position)) {
        ++n_pos;
        if (s->nees_position <= q95) ++in_pos;
      }
      if (s->box_nis >= 0.0) {
        ++n_nis;
        if (s->box_nis <= q95) ++in_nis;
      }
    }
    if (seed >= 0 && pos.k > 0) {
      ++counted;
      if (pos.band.contains(pos.mean)) ++inside;
    }
    append_format(&text, "%-6s %4d %-29s %-29s %-29s %-29s %6.0f%% %6.0f%%\n", who, pos.k, cell(pos).c_str(),
           cell(vel).c_str(), cell(nis).c_str(), cell(last).c_str(),
           n_pos > 0 ? 100.0 * double(in_pos) / double(n_pos) : NAN,
           n_nis > 0 ? 100.0 * double(in_nis) / double(n_nis) : NAN);
  };
  for (int seed : seeds) {
    char who[16];
    std::snprintf(who, sizeof who, "%d", seed);
    row(who, seed);
  }
  row("all", -1);
  append_format(&text, "NEES_pos inside its band on %d of %d seeds\n", inside, counted);
  return text;
}

std::string box_noise_table(const std::vector<StateSample>& samples, const std::vector<int>& seeds) {
  struct Quantity {
    const char* name;
    double (*value)(const StateSample&);
  };
  static constexpr Quantity kQuantities[] = {
      {"u (rad), the measurement against the truth", [](const StateSample& s) { return s.du; }},
      {"v (rad), the measurement against the truth", [](const StateSample& s) { return s.dv; }},
      {"ln s, the measurement against the truth", [](const StateSample& s) { return s.dlns; }},
      {"u (rad), through the reported attitude", [](const StateSample& s) { return s.seen_du; }},
      {"v (rad), through the reported attitude", [](const StateSample& s) { return s.seen_dv; }},
      {"expansion rate (1/s), the tracker's against -Z'/Z", [](const StateSample& s) { return s.rate_error_per_s; }},
      {"u (rad), the tracker's filtered box", [](const StateSample& s) { return s.det_du; }},
      {"v (rad), the tracker's filtered box", [](const StateSample& s) { return s.det_dv; }},
      {"ln s, the tracker's filtered box", [](const StateSample& s) { return s.det_dlns; }},
  };
  std::string text;
  for (const Quantity& q : kQuantities) {
    append_format(&text, "%s\n%-10s %7s %10s %10s %10s %10s %10s\n", q.name, "seed", "n", "mean", "std", "track_std", "white",
           "wander/rs");
    auto row = [&](const char* who, const std::vector<const StateSample*>& set) {
      const Moments m = moments_of(set, q.value);
      append_format(&text, "%-10s %7zu %+10.5f %10.5f %10.5f %10.5f %10.5f\n", who, m.n, m.mean, m.std, m.bias_std,
             m.white_std, m.wander_per_sqrt_s);
    };
    for (int seed : seeds) {
      char who[16];
      std::snprintf(who, sizeof who, "%d", seed);
      row(who, select(samples, seed, false, 0.0));
    }
    row("all", select(samples, -1, false, 0.0));
    for (int seed : seeds) {
      char who[16];
      std::snprintf(who, sizeof who, "not %d", seed);
      row(who, select(samples, seed, true, 0.0));
    }
  }
  return text;
}

std::string size_table(const std::vector<double>& sizes_m, const std::vector<int>& object_seeds,
                       const std::vector<int>& seeds) {
  std::string text;
  append_format(&text, "%-10s %5s %9s %9s\n", "seed", "n", "median_m", "ln_std");
  auto row = [&](const char* who, int seed, bool except) {
    std::vector<double> v, ln;
    for (std::size_t i = 0; i < sizes_m.size(); ++i) {
      if (seed >= 0 && (except ? object_seeds[i] == seed : object_seeds[i] != seed)) continue;
      v.push_back(sizes_m[i]);
      ln.push_back(std::log(sizes_m[i]));
    }
    append_format(&text, "%-10s %5zu %9.3f %9.3f\n", who, v.size(), quantile_of(v, 0.5), std_of(ln));
  };
  for (int seed : seeds) {
    char who[16];
    std::snprintf(who, sizeof who, "%d", seed);
    row(who, seed, false);
  }
  row("all", -1, false);
  for (int seed : seeds) {
    char who[16];
    std::snprintf(who, sizeof who, "not %d", seed);
    row(who, seed, true);
  }
  return text;
}

}  // namespace loom::host
