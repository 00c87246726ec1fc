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
// Here each octave -1 layer is blurred in two parts. In px of the doubled
// grid, cv::SIFT's layer i is G(t_i) * U(I), U the INTER_LINEAR doubling,
// with t_i^2 = (1.6 x 2^(i/3))^2 - (2 x 0.5)^2 (t_0 = 1.249, t_5 = 4.98).
// Ours is G(b) * U(G(a_i) * I): a_i in px of the input, blurred at the
// input's sampling (incrementally, layer from layer), then doubled, then
// a fixed b in px of the doubled grid on the doubled grid, with
//   (2 a_i)^2 + b^2 = t_i^2,
// so each layer's total variance is cv::SIFT's. Why b is needed at all:
// the doubling of a blurred image is piecewise bilinear, and a bilinear
// surface has its extrema on its nodes: with b = 0 every extremum would
// sit on an input pixel, where cv::SIFT's (blurred after the doubling) sit
// anywhere. The two differ only in the band the doubling aliases (above
// the input's Nyquist/2 in the doubled grid's spectrum); b's Gaussian, on
// top of the bilinear kernel, damps that band as cv::SIFT's does. Why b is
// not larger: it is the part paid on 4x the pixels. b <= t_0 (layer 0
// cannot take less than b). DogConfig::doubled_sigma_px says which b,
// and why; tests/unit/algo/expansion/test_dog_detector.cpp measures the
// agreement with cv::SIFT on rendered and real frames.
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
  // b (px of the doubled grid): the part of each octave -1 layer's blur
  // applied after the doubling (header comment). Measured against
  // cv::SIFT on the same images (test_dog_detector.cpp): the share of
  // keypoints matched grows with b up to t_0; the cost of the doubled
  // pass grows with b's kernel (4 b + 1 taps per side).
  double doubled_sigma_px = 1.249;
  // The first layers of octave -1 blurred on the doubled grid whole (b_i
  // = t_i, no blur at the input's sampling): the input's own sampling
  // cannot carry their blur (a_i < 1 px), a sampled Gaussian that narrow
  // passes twice a Gaussian's response at the input's Nyquist.
  int exact_layers = 2;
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
    float weight[2][12] = {};
  };
  void blur(const float* src, float* dst, int w, int h, double sigma);
  // The doubling and b's blur as tap records per output (build_taps) for
  // one b and one size. Octave -1 uses at most kMaxTapSets values of b:
  // one per exact layer and one for the rest.
  static constexpr int kMaxTapSets = 3;
  struct TapSet {
    double b = -1;  // -1: not built
    int w = 0, h = 0;
    float* col = nullptr;  // per output column: first input index, count, weights
    float* row = nullptr;  // the same per output row
    Phases col_phases;
  };
  const TapSet* taps_for(double b, int w, int h);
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
