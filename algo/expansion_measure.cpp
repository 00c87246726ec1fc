// Seed 000, Eq. (2)-(9). See expansion_measure.hpp.
#include "algo/expansion_measure.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

FreeZones free_zones(const BoundingBox& obstacle, float roi_width_px, float roi_height_px) {
  FreeZones z;
  z.left_px = std::max(0.0f, obstacle.min_x);
  z.right_px = std::max(0.0f, roi_width_px - obstacle.max_x);
  z.up_px = std::max(0.0f, obstacle.min_y);
  z.down_px = std::max(0.0f, roi_height_px - obstacle.max_y);
  return z;
}

const char* to_string(ExpansionSkip skip) {
  switch (skip) {
    case ExpansionSkip::kNone: return "evaluated";
    case ExpansionSkip::kWarmingUp: return "warming_up";
    case ExpansionSkip::kBadFrame: return "bad_frame";
    case ExpansionSkip::kNoFeatures: return "no_features";
    case ExpansionSkip::kTooFewPoints: return "too_few_points";
  }
  return "?";
}

void thresholds_for_interval(const ExpansionConfig& config, double interval_s, double* size_threshold,
                             double* area_threshold) {
  if (config.ttc_threshold_s > 0.0 && interval_s > 0.0) {
    const double linear = 1.0 + interval_s / config.ttc_threshold_s;
    // The paper pairs 1.2 (sizes) with 1.7 (areas): sizes lag the linear scale.
    const double size_share = (config.size_ratio_threshold - 1.0) / (std::sqrt(config.area_ratio_threshold) - 1.0);
    *area_threshold = linear * linear;
    *size_threshold = 1.0 + size_share * (linear - 1.0);
  } else {
    *area_threshold = config.area_ratio_threshold;
    *size_threshold = config.size_ratio_threshold;
  }
}

namespace {

double hull_area(Span<const Point2f> points, ExpansionScratch* scratch, FixedVector<Point2f, cap::kMaxMatches + 1>* hull) {
  scratch->hull_input.clear();
  for (const Point2f& p : points) scratch->hull_input.push_back(p);
  hull->resize(hull->capacity());
  const std::size_t n = convex_hull(scratch->hull_input.span(), hull->span());
  hull->resize(n);
  return polygon_area(Span<const Point2f>(hull->data(), n));
}

}  // namespace

double pairwise_distance_scale(Span<const Point2f> ref, Span<const Point2f> cur, float min_distance_px,
                               FixedVector<float, cap::kMaxPairwiseSamples>* ratios) {
  ratios->clear();
  const std::size_t n = ref.size();
  if (n < 2 || cur.size() != n) return 0;
  const std::size_t total_pairs = n * (n - 1) / 2;
  // Visit pairs (i, i + gap) for gap = 1, 2, ... so every point takes part early.
  const std::size_t wanted = std::min<std::size_t>(total_pairs, ratios->capacity());
  const float min_sq = min_distance_px * min_distance_px;
  std::size_t visited = 0;
  for (std::size_t gap = 1; gap < n && visited < wanted; ++gap) {
    for (std::size_t i = 0; i + gap < n && visited < wanted; ++i, ++visited) {
      const std::size_t j = i + gap;
      const float dxr = ref[i].x - ref[j].x, dyr = ref[i].y - ref[j].y;
      const float dr = dxr * dxr + dyr * dyr;
      if (dr < min_sq) continue;
      const float dxc = cur[i].x - cur[j].x, dyc = cur[i].y - cur[j].y;
      ratios->push_back(std::sqrt((dxc * dxc + dyc * dyc) / dr));
    }
  }
  if (ratios->empty()) return 0;
  float* mid = ratios->begin() + ratios->size() / 2;
  std::nth_element(ratios->begin(), mid, ratios->end());
  return *mid;
}

namespace {

bool centre_on_box(const Point2f& c, const BoundingBox& box, float margin_fraction) {
  const float mx = margin_fraction * box.width(), my = margin_fraction * box.height();
  return c.x >= box.min_x - mx && c.x <= box.max_x + mx && c.y >= box.min_y - my && c.y <= box.max_y + my;
}

// Peels off up to consensus_models similarity consensus sets from the
// growing matches and keeps, in scratch->inlier_mask, the most expanding
// one that is big enough and (when asked) has its centre on itself; when
// none qualifies, the largest set (so the ratios are still reported).
bool select_consensus(const ExpansionConfig& config, float roi_width_px, float roi_height_px,
                      ExpansionScratch* scratch, ExpansionResult* out, double* model_scale) {
  const std::size_t n = scratch->ref_points.size();
  SimilarityFitConfig fit;
  fit.max_iterations = config.consensus_iterations;
  fit.inlier_tolerance_px = config.consensus_tolerance_fraction * std::hypot(roi_width_px, roi_height_px);
  scratch->eligible_mask.resize(n);
  scratch->candidate_mask.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch->eligible_mask[i] = 1;
  const int min_points = std::max(3, config.min_kept_points);
  int best_kind = -1;  // 1: qualifies, 0: largest fallback
  double best_scale = 0;
  int remaining = static_cast<int>(n);
  for (int model = 0; model < std::max(1, config.consensus_models) && remaining >= min_points; ++model) {
    const SimilarityFitResult r = fit_similarity_ransac(
        scratch->ref_points.span(), scratch->cur_points.span(), fit, scratch->candidate_mask.span(),
        Span<const std::uint8_t>(scratch->eligible_mask.data(), n));
    if (!r.ok || r.inliers < min_points) break;
    ++out->consensus_sets;
    // The candidate's box on the current frame and its centre of expansion.
    BoundingBox box;
    bool first = true;
    for (std::size_t i = 0; i < n; ++i) {
      if (!scratch->candidate_mask[i]) continue;
      const Point2f& p = scratch->cur_points[i];
      if (first) {
        box = BoundingBox{p.x, p.y, p.x, p.y};
        first = false;
      }
      box.min_x = std::min(box.min_x, p.x);
      box.max_x = std::max(box.max_x, p.x);
      box.min_y = std::min(box.min_y, p.y);
      box.max_y = std::max(box.max_y, p.y);
      scratch->eligible_mask[i] = 0;
    }
    remaining -= r.inliers;
    Point2f centre;
    const bool has_centre = r.model.fixed_point(&centre);
    const bool on_it = has_centre && centre_on_box(centre, box, config.centre_margin_fraction);
    const bool qualifies = !config.require_centre_on_obstacle || on_it;
    const int kind = qualifies ? 1 : 0;
    const double s = r.model.scale();
    const bool better = kind > best_kind || (kind == 1 && s > best_scale);
    if (!better) continue;
    best_kind = kind;
    best_scale = s;
    out->expansion_centre = has_centre ? centre : Point2f{};
    out->centre_on_obstacle = on_it;
    for (std::size_t i = 0; i < n; ++i) scratch->inlier_mask[i] = scratch->candidate_mask[i];
  }
  *model_scale = best_scale;
  return best_kind >= 0;
}

}  // namespace

void measure_expansion(const FeatureFrame& ref, const FeatureFrame& cur, Span<const FeatureMatch> matches,
                       const ExpansionConfig& config, float roi_width_px, float roi_height_px,
                       ExpansionScratch* scratch, ExpansionResult* out) {
  out->matches = static_cast<int>(matches.size());
  out->growing = out->kept = 0;
  out->ratio_mkp = out->ratio_c = out->scale = out->scale_pairwise = out->scale_pairwise_all = 0;
  out->ttc_s = -1;
  out->state = out->hover = false;
  out->hull_area_ref_px2 = out->hull_area_cur_px2 = 0;
  out->obstacle_box = BoundingBox{};
  out->zones = FreeZones{};
  out->kept_ref.clear();
  out->kept_cur.clear();
  out->hull_ref.clear();
  out->hull_cur.clear();
  thresholds_for_interval(config, out->interval_s, &out->size_threshold, &out->area_threshold);

  // Eq. (2): keep the matches whose keypoint grows.
  scratch->ref_points.clear();
  scratch->cur_points.clear();
  scratch->size_ratios.clear();
  const float growth = 1.0f + config.growth_margin;
  for (const FeatureMatch& m : matches) {
    const Keypoint& a = ref.keypoint(m.ref_index);
    const Keypoint& b = cur.keypoint(m.cur_index);
    if (!(a.size_px > 0.0f) || !(b.size_px > a.size_px * growth)) continue;
    scratch->ref_points.push_back(Point2f{a.x_px, a.y_px});
    scratch->cur_points.push_back(Point2f{b.x_px, b.y_px});
    scratch->size_ratios.push_back(b.size_px / a.size_px);
  }
  const std::size_t n = scratch->ref_points.size();
  out->growing = static_cast<int>(n);
  out->scale_pairwise_all = pairwise_distance_scale(scratch->ref_points.span(), scratch->cur_points.span(),
                                                    0.02f * std::hypot(roi_width_px, roi_height_px),
                                                    &scratch->pair_ratios);

  // Departure: one expansion centre for the kept points.
  scratch->inlier_mask.resize(n);
  double model_scale = 0;
  out->consensus_sets = 0;
  out->centre_on_obstacle = false;
  if (config.expansion_consensus) {
    if (!select_consensus(config, roi_width_px, roi_height_px, scratch, out, &model_scale)) {
      out->skip = ExpansionSkip::kTooFewPoints;
      return;
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) scratch->inlier_mask[i] = 1;
  }

  double size_ratio_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!scratch->inlier_mask[i]) continue;
    out->kept_ref.push_back(scratch->ref_points[i]);
    out->kept_cur.push_back(scratch->cur_points[i]);
    size_ratio_sum += scratch->size_ratios[i];
  }
  out->kept = static_cast<int>(out->kept_ref.size());
  const int min_points = std::max(3, config.min_kept_points);
  if (out->kept < min_points) {
    out->skip = ExpansionSkip::kTooFewPoints;
    return;
  }
  out->skip = ExpansionSkip::kNone;

  out->ratio_mkp = size_ratio_sum / out->kept;  // Eq. (5)
  const float min_pair_px = 0.02f * std::hypot(roi_width_px, roi_height_px);
  out->scale_pairwise = pairwise_distance_scale(out->kept_ref.span(), out->kept_cur.span(), min_pair_px,
                                                &scratch->pair_ratios);
  out->hull_area_ref_px2 = hull_area(out->kept_ref.span(), scratch, &out->hull_ref);  // Eq. (3)-(4)
  out->hull_area_cur_px2 = hull_area(out->kept_cur.span(), scratch, &out->hull_cur);
  out->ratio_c = out->hull_area_ref_px2 > 0 ? out->hull_area_cur_px2 / out->hull_area_ref_px2 : 0;  // Eq. (6)
  out->scale = config.expansion_consensus ? model_scale : std::sqrt(std::max(0.0, out->ratio_c));
  if (out->scale > 1.0 && out->interval_s > 0) out->ttc_s = out->interval_s / (out->scale - 1.0);

  const double roi_area = double(roi_width_px) * roi_height_px;
  const bool big_enough = out->hull_area_cur_px2 >= config.min_hull_fraction * roi_area;
  // Eq. (7).
  const bool heading_at_it = !config.expansion_consensus || !config.require_centre_on_obstacle || out->centre_on_obstacle;
  out->state = big_enough && heading_at_it && out->ratio_mkp >= out->size_threshold && out->ratio_c >= out->area_threshold;
  // Algorithm 3: beyond these the obstacle is closer than about 50 cm.
  // They keep their proportion to the state thresholds when those follow the interval.
  const double hover_area = out->area_threshold * (config.hover_area_ratio / config.area_ratio_threshold);
  const double hover_size = out->size_threshold * (config.hover_size_ratio / config.size_ratio_threshold);
  out->hover = out->state && out->ratio_mkp > hover_size && out->ratio_c > hover_area;

  // Fig. 10 and Eq. (8)-(9) on the current frame's kept points.
  out->obstacle_box = bounding_box(out->kept_cur.span());
  out->zones = free_zones(out->obstacle_box, roi_width_px, roi_height_px);
}

}  // namespace loom
