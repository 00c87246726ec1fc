// The split-blur DoG detector (algo/expansion/dog_detector.hpp; seed 000
// section 3.1's SIFT keypoints, cv::SIFT's detector with octave -1's
// blurs split between the input's sampling and the doubled grid). First
// what it must share with cv::SIFT: the same keypoints, matched both ways
// (position within 0.5 px, size within 10 %), on rendered frontal clips
// and, when ../shared/data is there, on the real development frames; the
// floors asserted are below the shares measured (the test prints them).
// Then the detector's own properties: Gaussian blobs are found at their
// centre with a size proportional to their sigma, the sizes of a grown
// blob grow by its scale (Eq. 2 and Eq. 5 read that ratio), the
// orientation turns with the image, the strongest are kept when there are
// more than the output holds, and the same image gives the same bits.
#include <doctest/doctest.h>

#include <opencv2/features2d.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "algo/common/camera_roi.hpp"
#include "algo/expansion/dog_detector.hpp"
#include "host_sim/render/frontal_clip.hpp"
#include "tests/support/temp_folder.hpp"

using namespace loom;

namespace {


struct Blob {
  float x, y, sigma;
  float depth = 150.0f;
};

std::vector<std::uint8_t> blobs_image(int w, int h, const std::vector<Blob>& blobs) {
  std::vector<std::uint8_t> img(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double v = 200.0;
      for (const Blob& b : blobs) {
        const double dx = x - b.x, dy = y - b.y;
        v -= b.depth * std::exp(-(dx * dx + dy * dy) / (2.0 * b.sigma * b.sigma));
      }
      img[std::size_t(y * w + x)] = static_cast<std::uint8_t>(std::lround(std::max(0.0, v)));
    }
  return img;
}

struct Run {
  std::vector<DogKeypoint> kept;
  int found = 0;
};

Run detect(const std::vector<std::uint8_t>& img, int w, int h, int capacity = 300) {
  const DogConfig config;
  std::vector<float> storage(DogDetector::storage_floats(w, h, config));
  std::vector<DogKeypoint> candidates(DogDetector::candidate_storage(capacity));
  DogDetector detector;
  REQUIRE(detector.init(config, w, h, Span<float>(storage.data(), storage.size()),
                        Span<DogKeypoint>(candidates.data(), candidates.size())));
  Run run;
  run.kept.resize(std::size_t(capacity));
  const int n = detector.detect(GreyImageView{img.data(), w, h, w}, Span<DogKeypoint>(run.kept.data(), run.kept.size()),
                                &run.found);
  run.kept.resize(std::size_t(n));
  return run;
}

const DogKeypoint* nearest(const Run& run, float x, float y, float radius_px) {
  const DogKeypoint* best = nullptr;
  float best_d = radius_px;
  for (const DogKeypoint& k : run.kept) {
    const float d = std::hypot(k.x_px - x, k.y_px - y);
    if (d <= best_d) {
      best_d = d;
      best = &k;
    }
  }
  return best;
}

// A binary PGM (P5, 8 bit); empty when it is not one.
struct Pgm {
  int w = 0, h = 0;
  std::vector<std::uint8_t> pixels;
};

Pgm read_pgm(const std::string& path) {
  Pgm pgm;
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int maxval = 0;
  if (!(in >> magic >> pgm.w >> pgm.h >> maxval) || magic != "P5" || maxval != 255) return Pgm{};
  in.get();
  pgm.pixels.resize(std::size_t(pgm.w) * std::size_t(pgm.h));
  if (!in.read(reinterpret_cast<char*>(pgm.pixels.data()), std::streamsize(pgm.pixels.size()))) return Pgm{};
  return pgm;
}

// The shares of cv::SIFT's keypoints matched by the detector's and of the
// detector's matched by cv::SIFT's, over a set of frames, each cut to the
// detector's ROI (62 deg of a 92 deg camera, as ExpansionDetector's).
struct Agreement {
  int cv_count = 0, own_count = 0, cv_matched = 0, own_matched = 0, angles_close = 0;
  double cv_share() const { return cv_count > 0 ? double(cv_matched) / cv_count : 0.0; }
  double own_share() const { return own_count > 0 ? double(own_matched) / own_count : 0.0; }
  double angle_share() const { return own_matched > 0 ? double(angles_close) / own_matched : 0.0; }
};

bool same_keypoint(float x, float y, float size, const DogKeypoint& k) {
  return std::hypot(k.x_px - x, k.y_px - y) <= 0.5f && std::fabs(k.size_px / size - 1.0f) <= 0.1f;
}

void add_frame(const Pgm& frame, Agreement* agreement) {
  const PixelRect roi = diagonal_fov_roi(intrinsics_from_diagonal_fov(frame.w, frame.h, 92.0), 62.0);
  std::vector<std::uint8_t> pixels(std::size_t(roi.width) * std::size_t(roi.height));
  for (int y = 0; y < roi.height; ++y)
    for (int x = 0; x < roi.width; ++x)
      pixels[std::size_t(y * roi.width + x)] = frame.pixels[std::size_t((roi.y + y) * frame.w + roi.x + x)];
  // cv::SIFT as FeatureFrontend creates it (300 kept, contrast 0.02).
  const cv::Mat image(roi.height, roi.width, CV_8UC1, pixels.data());
  std::vector<cv::KeyPoint> theirs;
  cv::SIFT::create(300, 3, 0.02, 10.0, 1.6)->detect(image, theirs);
  const Run ours = detect(pixels, roi.width, roi.height, 300);
  agreement->cv_count += static_cast<int>(theirs.size());
  agreement->own_count += static_cast<int>(ours.kept.size());
  for (const cv::KeyPoint& t : theirs) {
    bool matched = false;
    for (const DogKeypoint& k : ours.kept) matched = matched || same_keypoint(t.pt.x, t.pt.y, t.size, k);
    agreement->cv_matched += matched ? 1 : 0;
  }
  for (const DogKeypoint& k : ours.kept) {
    bool matched = false;
    float best_angle = 360.0f;
    for (const cv::KeyPoint& t : theirs) {
      if (!same_keypoint(t.pt.x, t.pt.y, t.size, k)) continue;
      matched = true;
      best_angle = std::min(best_angle, std::fabs(std::remainder(k.angle_deg - t.angle, 360.0f)));
    }
    agreement->own_matched += matched ? 1 : 0;
    agreement->angles_close += matched && best_angle <= 5.0f ? 1 : 0;
  }
}

}  // namespace

TEST_CASE("split-blur dog: the same keypoints as cv::SIFT's on rendered frontal clips") {
  // One clip of each moving kind (procedural textures, no ../shared), every
  // 6th frame: about 60 frames (rendering the clips is most of the time).
  loom::test::TempFolder tmp;
  REQUIRE(tmp.ok());
  host::FrontalSetConfig config;
  Agreement agreement;
  int frames = 0;
  for (host::FrontalClipKind kind : {host::FrontalClipKind::kApproach, host::FrontalClipKind::kPassing})
    for (int index = 0; index < 1; ++index) {
      const host::FrontalClip clip = host::draw_frontal_clip(kind, index, 3, config);
      const std::string dir = tmp.file("clip_" + std::to_string(int(kind)) + "_" + std::to_string(index));
      std::string error;
      REQUIRE_MESSAGE(host::render_frontal_clip(clip, dir, &error), error);
      for (int n = 1; n <= 200; n += 6) {
        const Pgm frame = read_pgm(dir + "/frame_" + std::to_string(n) + ".pgm");
        if (frame.pixels.empty()) continue;  // past the end, or a dropped number
        add_frame(frame, &agreement);
        ++frames;
      }
    }
  std::printf("split-blur dog vs cv::SIFT, rendered: %d frames, %d / %d keypoints; cv's matched %.3f, ours matched "
              "%.3f, matched ours with cv's angle within 5 deg %.3f\n",
              frames, agreement.cv_count, agreement.own_count, agreement.cv_share(), agreement.own_share(),
              agreement.angle_share());
  REQUIRE(frames >= 40);
  // Measured with the defaults (exact_layers 6): 0.997 both ways, angles
  // 1.000; with exact_layers 2, 0.987 both ways. The floors leave room for
  // float summation orders, not for another sampling
  // (docs/size-expansion-detector.md, "The detector's scale space").
  CHECK(agreement.cv_share() >= 0.99);
  CHECK(agreement.own_share() >= 0.99);
  CHECK(agreement.angle_share() >= 0.99);
}

TEST_CASE("split-blur dog: the same keypoints as cv::SIFT's on the real development frames (when present)") {
  const std::string data = std::string(LOOM_SOURCE_DIR) + "/../shared/data";
  Agreement agreement;
  int frames = 0;
  for (const char* seq : {"himax/test_2", "himax/test_10", "himax/test_15", "himax/test_23", "zurich/DSCN2571",
                          "zurich/GOPR0200"})
    for (int n = 1; n <= 220; n += 10) {
      const Pgm frame = read_pgm(data + "/" + seq + "/frame_" + std::to_string(n) + ".pgm");
      if (frame.pixels.empty()) continue;
      add_frame(frame, &agreement);
      ++frames;
    }
  if (frames == 0) {
    MESSAGE("no development data at " << data << ": skipped");
    return;
  }
  std::printf("split-blur dog vs cv::SIFT, real: %d frames, %d / %d keypoints; cv's matched %.3f, ours matched "
              "%.3f, matched ours with cv's angle within 5 deg %.3f\n",
              frames, agreement.cv_count, agreement.own_count, agreement.cv_share(), agreement.own_share(),
              agreement.angle_share());
  // Measured with the defaults: 0.998 of cv::SIFT's matched, 0.997 of
  // ours, angles 0.999 (exact_layers 2: 0.985 and 0.987).
  CHECK(agreement.cv_share() >= 0.99);
  CHECK(agreement.own_share() >= 0.99);
  CHECK(agreement.angle_share() >= 0.99);
}

TEST_CASE("split-blur dog: blobs are found at their centre, with a size proportional to their sigma, octave -1 included") {
  const int w = 200, h = 150;
  // sigma 2 px is octave -1's (keypoint sigma 1-1.6 px); 4 and 8 px octave 0 and 1.
  const std::vector<Blob> blobs = {{40, 40, 2.0f}, {120, 45, 4.0f}, {70, 105, 8.0f}};
  const Run run = detect(blobs_image(w, h, blobs), w, h);
  float size_per_sigma[3];
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    const Blob& b = blobs[i];
    CAPTURE(b.sigma);
    const DogKeypoint* k = nearest(run, b.x, b.y, 2.0f);
    REQUIRE(k != nullptr);
    CHECK(std::hypot(k->x_px - b.x, k->y_px - b.y) < 0.5f);
    size_per_sigma[i] = k->size_px / b.sigma;
  }
  CHECK(nearest(run, 40, 40, 2.0f)->octave == -1);
  // cv::SIFT's size for a Gaussian blob is about 1.77 sigma (measured with
  // OpenCV 4.6 on the same images: 3.53 px at sigma 2, 7.1 at 4, 14.2 at 8).
  for (float r : size_per_sigma) CHECK(r == doctest::Approx(1.77).epsilon(0.08));
  // Nothing but the blobs (each may carry several orientations).
  for (const DogKeypoint& k : run.kept) {
    bool on_blob = false;
    for (const Blob& b : blobs) on_blob = on_blob || std::hypot(k.x_px - b.x, k.y_px - b.y) < 2.0f;
    CHECK(on_blob);
  }
}

TEST_CASE("split-blur dog: a blob grown by 20 % reads a size ratio of 1.2, at octave -1's scales and above") {
  for (float sigma : {2.0f, 3.0f, 5.0f}) {
    CAPTURE(sigma);
    const int w = 160, h = 120;
    const Run a = detect(blobs_image(w, h, {{80, 60, sigma}}), w, h);
    const Run b = detect(blobs_image(w, h, {{80, 60, sigma * 1.2f}}), w, h);
    const DogKeypoint* ka = nearest(a, 80, 60, 1.5f);
    const DogKeypoint* kb = nearest(b, 80, 60, 1.5f);
    REQUIRE(ka != nullptr);
    REQUIRE(kb != nullptr);
    CHECK(kb->size_px / ka->size_px == doctest::Approx(1.2).epsilon(0.05));
  }
}

TEST_CASE("split-blur dog: the orientation turns with the image") {
  // An elongated blob (two overlapping blobs) seen as is and mirrored left
  // to right: a dominant direction of theta becomes 180 - theta. Small
  // enough for octave -1, whose samples mirror onto each other: output m
  // of the doubled grid reads input m / 2 - 1/4, so m and 2 w - 1 - m are
  // mirror images, and a keypoint at x (cv::KeyPoint's coordinates, a
  // quarter pixel right of the input's) mirrors to w - 1/2 - x.
  const int w = 161, h = 120;
  const std::vector<std::uint8_t> img = blobs_image(w, h, {{80, 60, 1.5f}, {82, 59, 1.0f, 90.0f}});
  std::vector<std::uint8_t> mirrored(img.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) mirrored[std::size_t(y * w + x)] = img[std::size_t(y * w + (w - 1 - x))];
  const Run a = detect(img, w, h);
  const Run b = detect(mirrored, w, h);
  const DogKeypoint* ka = nearest(a, 81, 59.5f, 2.0f);
  REQUIRE(ka != nullptr);
  REQUIRE(ka->octave == -1);
  // The mirrored keypoint with the expected angle exists at the mirrored place.
  bool found = false;
  const float expected = std::fmod(540.0f - ka->angle_deg, 360.0f);
  for (const DogKeypoint& k : b.kept) {
    if (std::hypot(k.x_px - (float(w) - 0.5f - ka->x_px), k.y_px - ka->y_px) > 0.1f) continue;
    const float d = std::fabs(std::remainder(k.angle_deg - expected, 360.0f));
    found = found || d < 3.0f;
  }
  CHECK(found);
}

TEST_CASE("split-blur dog: with more keypoints than the output holds, the strongest are kept and the excess is counted") {
  const int w = 200, h = 150;
  std::vector<Blob> blobs;
  for (int i = 0; i < 6; ++i)
    blobs.push_back({30.0f + 28.0f * float(i), 75.0f, 3.0f, 40.0f + 20.0f * float(i)});  // deeper to the right
  const std::vector<std::uint8_t> img = blobs_image(w, h, blobs);
  const Run all = detect(img, w, h);
  REQUIRE(all.found == static_cast<int>(all.kept.size()));
  REQUIRE(all.found >= 6);
  const Run few = detect(img, w, h, 3);
  CHECK(few.kept.size() == 3);
  CHECK(few.found == all.found);  // more found than kept: the caller marks the frame truncated
  for (const DogKeypoint& k : few.kept) CHECK(k.x_px > 30.0f + 28.0f * 2.5f);  // the three deepest blobs
  for (std::size_t i = 1; i < few.kept.size(); ++i) CHECK(few.kept[i - 1].response >= few.kept[i].response);
}

TEST_CASE("split-blur dog: the same image gives the same keypoints, bit for bit") {
  const int w = 160, h = 120;
  const std::vector<std::uint8_t> img = blobs_image(w, h, {{50, 50, 3.0f}, {110, 70, 6.0f}});
  const Run a = detect(img, w, h), b = detect(img, w, h);
  REQUIRE(a.kept.size() == b.kept.size());
  for (std::size_t i = 0; i < a.kept.size(); ++i) {
    CHECK(a.kept[i].x_px == b.kept[i].x_px);
    CHECK(a.kept[i].size_px == b.kept[i].size_px);
    CHECK(a.kept[i].angle_deg == b.kept[i].angle_deg);
  }
}
