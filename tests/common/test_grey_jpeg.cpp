// Grey JPEG in and out on libjpeg-turbo, checked against OpenCV's own codec (which the daemon no
// longer loads): the same pixels decoded, pictures that survive a round trip, and every refusal
// naming why. Cost: milliseconds.
#include <catch2/catch.hpp>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "ugvwatch/common/grey_jpeg.hpp"

using namespace ugvwatch;

namespace {

// Something with edges and texture for the DCT to work on.
cv::Mat picture(int width, int height, int channels) {
  cv::Mat image(height, width, CV_8UC(channels));
  cv::RNG rng(7);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, {0, 0}, 2.0);
  cv::rectangle(image, {width / 4, height / 4}, {width / 2, height / 2}, cv::Scalar::all(250), cv::FILLED);
  return image;
}

std::vector<std::uint8_t> opencv_jpeg(const cv::Mat& image, int quality = 90) {
  std::vector<std::uint8_t> bytes;
  REQUIRE(cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}));
  return bytes;
}

}  // namespace

TEST_CASE("grey JPEG: decoding gives OpenCV's grey pixels, for grey and colour JPEGs alike",
          "[common][jpeg]") {
  for (const int channels : {1, 3}) {
    const auto jpeg = opencv_jpeg(picture(72, 40, channels));
    const cv::Mat expected = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
    REQUIRE(expected.size() == cv::Size(72, 40));

    // Into rows wider than the picture, as a frame with padding has them; the padding is left alone.
    const std::size_t stride = 80;
    std::vector<std::uint8_t> out(stride * 40, 7);
    const auto decoded = decode_grey_jpeg(jpeg, {72, 40}, out.data(), stride);
    REQUIRE(decoded.ok());
    const cv::Mat got(40, 72, CV_8UC1, out.data(), stride);
    CHECK(cv::norm(got, expected, cv::NORM_INF) == 0.0);
    CHECK(out[72] == 7);
  }
}

TEST_CASE("grey JPEG: an encoded picture is a JPEG of it, at the quality asked", "[common][jpeg]") {
  const cv::Mat grey = picture(100, 60, 1);
  // A view into a wider image: rows 128 bytes apart.
  cv::Mat wide(60, 128, CV_8UC1, cv::Scalar(0));
  grey.copyTo(wide(cv::Rect(0, 0, 100, 60)));
  const cv::Mat view = wide(cv::Rect(0, 0, 100, 60));
  const auto high = encode_grey_jpeg(view.data, {100, 60}, view.step[0], 95);
  const auto low = encode_grey_jpeg(view.data, {100, 60}, view.step[0], 20);
  REQUIRE(high.ok());
  REQUIRE(low.ok());
  CHECK(low->size() < high->size());
  const cv::Mat back = cv::imdecode(*high, cv::IMREAD_UNCHANGED);
  REQUIRE(back.type() == CV_8UC1);
  REQUIRE(back.size() == cv::Size(100, 60));
  CHECK(cv::norm(back, grey, cv::NORM_L1) / static_cast<double>(grey.total()) <
        2.0);  // mean error, grey levels
  // And our own decoder reads it back to the same pixels as OpenCV's.
  std::vector<std::uint8_t> ours(100 * 60);
  REQUIRE(decode_grey_jpeg(*high, {100, 60}, ours.data(), 100).ok());
  CHECK(cv::norm(cv::Mat(60, 100, CV_8UC1, ours.data()), back, cv::NORM_INF) == 0.0);
}

TEST_CASE("grey JPEG: what is not a whole JPEG of the expected size is refused, saying why",
          "[common][jpeg]") {
  const auto jpeg = opencv_jpeg(picture(64, 48, 1));
  std::vector<std::uint8_t> out(64 * 48);

  const auto other_size = decode_grey_jpeg(jpeg, {48, 64}, out.data(), 48);
  REQUIRE_FALSE(other_size.ok());
  CHECK_THAT(other_size.error_text(), Catch::Contains("64x48") && Catch::Contains("48x64"));

  const std::vector<std::uint8_t> garbage(200, 0x5A);
  const auto not_jpeg = decode_grey_jpeg(garbage, {64, 48}, out.data(), 64);
  REQUIRE_FALSE(not_jpeg.ok());
  CHECK_THAT(not_jpeg.error_text(), Catch::Contains("JPEG"));

  // Cut off in the middle of its entropy-coded data: libjpeg would fill the rest with grey.
  const std::vector<std::uint8_t> cut(jpeg.begin(),
                                      jpeg.begin() + static_cast<std::ptrdiff_t>(jpeg.size() / 2));
  const auto truncated = decode_grey_jpeg(cut, {64, 48}, out.data(), 64);
  REQUIRE_FALSE(truncated.ok());
  CHECK_THAT(truncated.error_text(), Catch::Contains("end", Catch::CaseSensitive::No));

  CHECK_THAT(decode_grey_jpeg({}, {64, 48}, out.data(), 64).error_text(), Catch::Contains("no JPEG data"));
  CHECK_FALSE(decode_grey_jpeg(jpeg, {64, 48}, out.data(), 32).ok());  // rows narrower than the picture

  const cv::Mat grey = picture(16, 16, 1);
  CHECK_THAT(encode_grey_jpeg(grey.data, {16, 16}, 16, 0).error_text(), Catch::Contains("quality 0"));
  CHECK_THAT(encode_grey_jpeg(grey.data, {16, 16}, 16, 101).error_text(), Catch::Contains("quality 101"));
  CHECK_FALSE(encode_grey_jpeg(grey.data, {0, 16}, 16, 80).ok());
  CHECK_FALSE(encode_grey_jpeg(nullptr, {16, 16}, 16, 80).ok());
}
