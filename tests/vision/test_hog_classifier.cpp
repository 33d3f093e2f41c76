#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "ugvwatch/vision/hog_classifier.hpp"

using namespace ugvwatch::vision;

namespace {

cv::Mat textured(cv::Size size, std::uint64_t seed) {
  cv::Mat image(size, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, {0, 0}, 2.0);
  return image;
}

}  // namespace

TEST_CASE("vision: the paper's HOG has 3780 values per 64 x 128 window", "[vision][hog]") {
  const cv::HOGDescriptor hog = make_paper_hog();
  CHECK(hog.winSize == cv::Size(64, 128));
  CHECK(hog.blockSize == cv::Size(16, 16));
  CHECK(hog.blockStride == cv::Size(8, 8));
  CHECK(hog.cellSize == cv::Size(8, 8));
  CHECK(hog.nbins == 9);
  // 7 x 15 block positions, 4 cells each, 9 bins.
  CHECK(hog.getDescriptorSize() == 7 * 15 * 4 * 9);
  const HogClassifier classifier(default_people_model());
  std::vector<float> descriptor;
  classifier.describe(textured({64, 128}, 1), descriptor);
  CHECK(descriptor.size() == 3780);
  CHECK_THROWS_AS(classifier.describe(textured({64, 120}, 1), descriptor), std::invalid_argument);
}

TEST_CASE("vision: window scores of a level equal descriptor . weights + bias of each window",
          "[vision][hog]") {
  const HogClassifier classifier(default_people_model());
  const cv::Mat level = textured({64 + 3 * 8 + 5, 128 + 2 * 8 + 3}, 2);
  std::vector<WindowScore> scores;
  classifier.score_windows(level, 8, scores);
  // (93 - 64) / 8 + 1 = 4 columns, (147 - 128) / 8 + 1 = 3 rows, row by row.
  REQUIRE(scores.size() == 12);
  CHECK(scores[1].top_left == cv::Point(8, 0));
  CHECK(scores[4].top_left == cv::Point(0, 8));
  // Independent path: the descriptor of each window computed in place (same image context) and
  // the dot product with the model's weights.
  const cv::HOGDescriptor hog = make_paper_hog();
  const auto& model = classifier.model();
  for (const auto& s : scores) {
    std::vector<float> d;
    hog.compute(level, d, cv::Size(8, 8), cv::Size(0, 0), {s.top_left});
    REQUIRE(d.size() == 3780);
    double expected = model.bias;
    for (std::size_t i = 0; i < d.size(); ++i) expected += double(d[i]) * double(model.weights[i]);
    CHECK(s.score == Approx(expected).margin(1e-4));
  }
  // An image exactly one window large has one window; smaller ones none.
  classifier.score_windows(level(cv::Rect(0, 0, 64, 128)), 8, scores);
  CHECK(scores.size() == 1);
  classifier.score_windows(level(cv::Rect(0, 0, 63, 128)), 8, scores);
  CHECK(scores.empty());
}

TEST_CASE("vision: the default model is OpenCV's people detector", "[vision][hog]") {
  const auto model = default_people_model();
  const auto detector = cv::HOGDescriptor::getDefaultPeopleDetector();
  REQUIRE(detector.size() == 3781);
  REQUIRE(model.weights.size() == 3780);
  CHECK(model.weights.front() == detector.front());
  CHECK(model.bias == Approx(detector.back()));
  CHECK(model.true_negative_rate > 0.9);
  CHECK(model.true_negative_rate < 1.0);
  CHECK(model.platt.a < 0.0);  // higher scores mean more likely a person
}

TEST_CASE("vision: window scores of a view read the pixels around it as OpenCV's detect does",
          "[vision][hog]") {
  const HogClassifier classifier(default_people_model());
  cv::HOGDescriptor hog = make_paper_hog();
  std::vector<float> svm(classifier.model().weights);
  svm.push_back(static_cast<float>(classifier.model().bias));
  hog.setSVMDetector(svm);
  const cv::Mat image = textured({200, 260}, 4);
  HogBlockGrid blocks;
  std::vector<WindowScore> ours;
  // Inside the image (the gradient at the view's edges reads the image beyond them), at its top
  // left corner and at its bottom right corner (mirrored there), and the whole image.
  for (const cv::Rect& r : {cv::Rect(13, 21, 64 + 24, 128 + 16), cv::Rect(0, 0, 64 + 8, 128 + 8),
                            cv::Rect(200 - 72, 260 - 136, 72, 136), cv::Rect(0, 0, 200, 260)}) {
    const cv::Mat view = image(r);
    classifier.score_windows(view, 8, blocks, ours);
    std::vector<cv::Point> locations;
    std::vector<double> theirs;
    hog.detect(view, locations, theirs, -std::numeric_limits<double>::max(), cv::Size(8, 8), cv::Size(0, 0));
    INFO("view " << r);
    REQUIRE(ours.size() == theirs.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
      CHECK(ours[i].top_left == locations[i]);
      CHECK(ours[i].score == Approx(theirs[i]).margin(1e-4));
    }
  }
}
