// See opencv_dispatch_pin.hpp.
#include "host_sim/app/opencv_dispatch_pin.hpp"

#include <opencv2/core/utility.hpp>

#include <array>

namespace loom::host {

namespace {

struct Feature {
  int id;            // CV_CPU_*
  const char* name;  // OpenCV's name for OPENCV_CPU_DISABLE
  bool disable;      // named in the variable (not the AVX-512 ones: see the header)
};

// Every x86 feature OpenCV 4.6 dispatches on above its SSE2 baseline
// (cv::getBuildInformation(), "Dispatched code generation"). x86 only:
// elsewhere some ids name the board's own features (CV_CPU_FP16 is also
// ARM's half floats), and counting there counts the board's own kernels.
#if defined(__x86_64__) || defined(__i386__)
constexpr std::array kAboveBaseline{
    Feature{CV_CPU_SSE3, "SSE3", true},     Feature{CV_CPU_SSSE3, "SSSE3", true},
    Feature{CV_CPU_SSE4_1, "SSE4.1", true}, Feature{CV_CPU_SSE4_2, "SSE4.2", true},
    Feature{CV_CPU_POPCNT, "POPCNT", true}, Feature{CV_CPU_FP16, "FP16", true},
    Feature{CV_CPU_AVX, "AVX", true},       Feature{CV_CPU_FMA3, "FMA3", true},
    Feature{CV_CPU_AVX2, "AVX2", true},     Feature{CV_CPU_AVX_512F, "AVX512F", false},
};
#else
constexpr std::array<Feature, 0> kAboveBaseline{};  // nothing to pin
#endif

}  // namespace

std::string opencv_dispatch_features_above_baseline() {
  std::string list;
  for (const Feature& f : kAboveBaseline) {
    if (!f.disable || !cv::checkHardwareSupport(f.id)) continue;
    if (!list.empty()) list += ",";
    list += f.name;
  }
  return list;
}

bool opencv_dispatch_at_baseline(std::string* on) {
  on->clear();
  for (const Feature& f : kAboveBaseline) {
    if (!cv::checkHardwareSupport(f.id)) continue;
    if (!on->empty()) *on += ",";
    *on += f.name;
  }
  return on->empty();
}

}  // namespace loom::host
