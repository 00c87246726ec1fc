#include "host_sim/app/detector_options.hpp"

namespace loom::host {

namespace {
bool parse_feature(const std::string& s, FeatureKind* kind) {
  if (s == "sift") *kind = FeatureKind::kSift;
  else if (s == "orb") *kind = FeatureKind::kOrb;
  else if (s == "brisk") *kind = FeatureKind::kBrisk;
  else if (s == "akaze") *kind = FeatureKind::kAkaze;
  else return false;
  return true;
}

}  // namespace

bool detector_config_from_args(const CliArgs& args, ExpansionDetectorConfig* config, std::string* error) {
  // The ranges of kDetectorOptions (the callers' check() refuses unknown options).
  *error = args.check_values({kDetectorOptions});
  if (!error->empty()) return false;
  if (args.has("--paper")) *config = ExpansionDetectorConfig::paper();
  if (args.has("--feature") && !parse_feature(args.get("--feature", ""), &config->features.kind)) {
    *error = "--feature takes sift, orb, brisk or akaze";
    return false;
  }
  if (args.has("--sift-detector")) {
    const std::string v = args.get("--sift-detector", "");
    if (v != "split" && v != "opencv") {
      *error = "--sift-detector takes split or opencv";
      return false;
    }
    config->features.sift_detector = v == "split" ? SiftDetector::kSplitBlur : SiftDetector::kOpenCv;
  }
  // Each value within its option's range (check_values above); absent, the default stays.
  config->interval_s = args.get_double("--interval-s", config->interval_s);
  config->ttc_threshold_s = args.get_double("--ttc-threshold-s", config->ttc_threshold_s);
  config->match_ratio = static_cast<float>(args.get_double("--ratio", config->match_ratio));
  config->area_ratio_threshold = args.get_double("--area-threshold", config->area_ratio_threshold);
  config->size_ratio_threshold = args.get_double("--size-threshold", config->size_ratio_threshold);
  config->camera_fov_diag_deg = args.get_double("--camera-fov-diag-deg", config->camera_fov_diag_deg);
  // 0 turns the looming test and the noise tests off.
  config->relative_ttc_threshold_s = args.get_double("--relative-ttc-threshold-s", config->relative_ttc_threshold_s);
  config->noise_sigmas = args.get_double("--noise-sigmas", config->noise_sigmas);
  if (args.has("--no-in-path")) config->require_in_path = false;
  config->fill_ttc_threshold_s = args.get_double("--fill-ttc-s", config->fill_ttc_threshold_s);
  config->fill_fraction_of_roi = args.get_double("--fill-fraction", config->fill_fraction_of_roi);
  config->interval_frames = args.get_int("--interval-frames", config->interval_frames);
  config->assumed_speed_mps = args.get_double("--speed-mps", config->assumed_speed_mps);
  if (args.has("--no-vehicle-state")) config->use_vehicle_state = false;
  config->detection_lead_s = args.get_double("--detection-lead-s", config->detection_lead_s);
  return true;
}

}  // namespace loom::host
