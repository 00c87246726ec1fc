// The test binaries' entry point: OpenCV on one thread, as in flight, so
// timings and heap counts are the module's own; then doctest.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <opencv2/core.hpp>

int main(int argc, char** argv) {
  cv::setNumThreads(0);
  return doctest::Context(argc, argv).run();
}
