// Seed 000, section 3.1 (DetectKeypoints: SIFT keypoints): Lowe's
// difference-of-Gaussians detector as OpenCV 4.6's cv::SIFT::detect runs
// it, on the same sampling, with octave -1's blurs made cheaper: a
// departure in cost, not in method (FeatureConfig::sift_detector =
// kSplitBlur).
//
// What is cv::SIFT's: 3 layers per octave, base sigma 1.6, input sigma
// 0.5, first octave -1 on the image doubled by INTER_LINEAR (so octave -1
// has 2x the samples per side, and a keypoint's coordinates are those of
// cv::KeyPoint in the input's pixels), each octave's base every 2nd sample
// of the layer of twice its sigma, Gaussians cut at 4 sigma (OpenCV's cut
// for float images) with reflect-101 borders, extrema over 26 neighbours
// (ties count) above cv::SIFT's integer pre-threshold, the quadratic
// refinement in x, y and scale, the contrast and edge tests, 36-bin
// orientation histograms with peaks above 80 % (one keypoint each),
// exact duplicates removed, the strongest kept by response.
//
// What departs, and why: cv::SIFT blurs octave -1 on the doubled grid,
// each layer from the one before: 4x the pixels and 2x the taps of the
// same blur at the input's sampling, about 3/4 of its detection time.
// In px of the doubled grid, cv::SIFT's layer i is G(t_i) * U(I), U the
// INTER_LINEAR doubling, with t_i^2 = (1.6 x 2^(i/3))^2 - (2 x 0.5)^2
// (t_0 = 1.249, t_5 = 4.98). Here it is G(b_i) * U(G(a_i) * I):
//   (2 a_i)^2 + b_i^2 = t_i^2,
// a_i in px of the input, blurred at the input's sampling (incrementally,
// layer from layer), b_i in px of the doubled grid, applied after the
// doubling; each layer's total variance is cv::SIFT's. The doubling and
// G(b_i) are one separable filter of the input (build_taps): output m
// reads input m / 2 - 1/4, so the doubling's interpolated samples are
// never formed and each output takes about half of b_i's taps, and no
// layer is blurred from another on the doubled grid.
// Why b_i cannot be 0: the doubling of a blurred image is piecewise
// bilinear, and a bilinear surface has its extrema on its nodes: every
// extremum would sit on an input pixel, where cv::SIFT's sit anywhere.
// Why a_i is not large: a sampled Gaussian narrower than about 1 px
// (a_i < 1) is not a Gaussian: at the input's Nyquist it passes about
// twice a Gaussian's response (sigma 0.61 px: 0.31 against 0.16), which
// is the band the DoG's smallest layers see; the split then finds 15 %
// more keypoints than cv::SIFT at sigma 0.8-1 px. So the first
// exact_layers take b_i = t_i (a_i = 0: G(t_i) * U(I) exactly, up to one
// Gaussian cut at 4 t_i instead of a chain of cuts), the rest b_i =
// doubled_sigma_px with a_i >= 0.99 px. The default blurs all six layers
// so (DogConfig::exact_layers: why, and what fewer would give).
// Octaves >= 0 are cv::SIFT's (their base every 2nd sample of octave -1's
// layer 3, on cv::SIFT's grid).
//
// Pure and deterministic: all buffers are carved by the caller at init.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/image_view.hpp"
#include "core/span.hpp"

namespace loom {

struct DogConfig {
  int layers_per_octave = 3;         // Lowe's (and OpenCV's) 3 scales per octave
  double contrast_threshold = 0.02;  // as cv::SIFT's: |DoG| x layers_per_octave of an image in [0, 1]
  double edge_threshold = 10.0;      // as cv::SIFT's: ratio of the principal curvatures
  double base_sigma = 1.6;           // Lowe's sigma of octave 0 (px of octave 0)
  double input_sigma = 0.5;          // the blur the camera is assumed to have (px of the input), Lowe's
  // b (px of the doubled grid): the part of octave -1's layers after
  // exact_layers applied after the doubling (header comment); at most t_0
  // = 1.249, the whole of layer 0's blur, and then a_i >= 0.99 px of the
  // input for the layers after the first two.
  double doubled_sigma_px = 1.249;
  // The first layers of octave -1 blurred on the doubled grid whole (b_i
  // = t_i). Measured against cv::SIFT's keypoints (position within 0.5 px,
  // size within 10 %; 40 development frames, both ways) and at the detect
  // task (loom_sim budget-check, pi4, mean / max, cv::SIFT 62.96 / 68.70 M):
  //   0: 96.7 / 81.3 % (the sampled Gaussians of a_i < 1 px)
  //   2: 98.6 / 99.1 %, 43.3 / 49.0 M; the rendered frontal set's passing
  //      flags 1.10 per 1000 against cv::SIFT's 0.32 (seeds 1-5)
  //   6: 99.7 / 99.8 %, 48.9 / 54.8 M; passing flags 0.55 per 1000
  // The default is 6: the frontal scores move with the last percent of
  // keypoints (docs/size-expansion-detector.md, "The detector's scale space").
  int exact_layers = 6;
};

struct DogKeypoint {
  float x_px = 0, y_px = 0;  // as cv::KeyPoint::pt: the input's pixels
  float size_px = 0;         // as cv::KeyPoint::size: 2 x the keypoint's sigma (px of the input)
  float angle_deg = 0;       // as cv::KeyPoint::angle: [0, 360)
  float response = 0;        // |interpolated DoG| of an image in [0, 1]
  int octave = 0;            // -1, 0, 1 ...
};

class DogDetector {
 public:
  // Floats of storage init needs for images up to width_px x height_px.
  static std::size_t storage_floats(int width_px, int height_px, const DogConfig& config);
  // Keypoints kept at most between detection and the choice of the strongest.
  static constexpr int kMaxCandidates = 4096;
  static std::size_t candidate_storage(int max_keypoints);

  bool init(const DogConfig& config, int max_width_px, int max_height_px, Span<float> storage,
            Span<DogKeypoint> candidates);

  // Writes the strongest keypoints (by response, at most out.size()) to
  // `out`, returns their count. `found` (nullable): how many passed every
  // test (duplicates removed) before the strongest were kept; more than
  // out.size() means the frame was truncated.
  int detect(const GreyImageView& image, Span<DogKeypoint> out, int* found);

 private:
  // The outputs of one axis away from its borders repeat one pattern per
  // parity (output 2 i reads inputs i + offset ...): [begin, end) in i.
  struct Phases {
    int begin = 0, end = 0;
    int offset[2] = {}, count[2] = {};
    float weight[2][24] = {};
  };
  void blur(const float* src, float* dst, int w, int h, double sigma);
  // The doubling and b's blur as tap records per output (build_taps) for
  // one b and one size. Octave -1 uses at most kMaxTapSets values of b:
  // one per exact layer and one for the rest.
  static constexpr int kMaxTapSets = 7;
  struct TapSet {
    double b = -1;  // -1: not built
    int w = 0, h = 0;
    float* col = nullptr;  // per output column: first input index, count, weights
    float* row = nullptr;  // the same per output row
    Phases col_phases;
  };
  const TapSet* taps_for(double b, int w, int h);
  double layer_doubled_sigma(int i) const;
  void upsample_blur(const TapSet& set, const float* src, float* dst, int w, int h);
  void build_taps(int n, double sigma, float* taps, Phases* phases) const;
  void find_extrema(int octave, int w, int h);
  void add_keypoints(int octave, int layer, int x, int y, int w, int h);

  DogConfig config_;
  int max_w_ = 0, max_h_ = 0;
  int layers_ = 3;
  float* gauss_[8] = {};  // the Gaussian layers of one octave (layers + 3)
  float* dog_[8] = {};    // their differences (layers + 2)
  float* native_[2] = {};  // octave -1's layers at the input's sampling, ping-pong
  float* tmp_ = nullptr;   // the separable passes' intermediate
  float* row_ = nullptr;   // one padded row
  TapSet tap_sets_[kMaxTapSets];
  Span<DogKeypoint> candidates_;
  int candidate_count_ = 0;
  int found_ = 0;
  bool ready_ = false;
};

}  // namespace loom
