#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "ugvwatch/camera/mono8_converter.hpp"

using ugvwatch::Frame;
using namespace ugvwatch::camera;

namespace {

SourceImage image_of(SourceFormat format, int width, int height, std::size_t stride,
                     const std::vector<std::uint8_t>& bytes) {
  return {format, width, height, stride, bytes};
}

// ITU-R BT.601 luma, the weights every RGB-to-grey conversion here is specified by.
int luma(int r, int g, int b) {
  return static_cast<int>(std::lround(0.299 * r + 0.587 * g + 0.114 * b));
}

// A uniform colour seen through a Bayer mosaic whose top-left 2x2 cell is `pattern` ("RGGB", ...).
std::vector<std::uint8_t> mosaic(const char* pattern, int width, int height, int r, int g, int b) {
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(width * height));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const char c = pattern[(y % 2) * 2 + (x % 2)];
      raw[static_cast<std::size_t>(y * width + x)] = static_cast<std::uint8_t>(c == 'R'   ? r
                                                                               : c == 'G' ? g
                                                                                          : b);
    }
  }
  return raw;
}

}  // namespace

TEST_CASE("camera: mono8 is copied row by row without the row padding", "[camera][convert]") {
  const int width = 5, height = 3;
  const std::size_t stride = 8;
  std::vector<std::uint8_t> bytes(stride * height, 0xEE);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) bytes[y * stride + x] = static_cast<std::uint8_t>(10 * y + x);
  Mono8Converter converter;
  Frame out;
  REQUIRE(converter.convert(image_of(SourceFormat::mono8, width, height, stride, bytes), out).ok());
  CHECK(out.width == width);
  CHECK(out.height == height);
  CHECK(out.stride == width);
  REQUIRE(out.pixels.size() == 15);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) CHECK(out.pixels[y * width + x] == 10 * y + x);
}

TEST_CASE("camera: 16-bit mono keeps the high byte, in either byte order", "[camera][convert]") {
  const int width = 4, height = 2;
  std::vector<std::uint16_t> values;
  for (int i = 0; i < width * height; ++i) values.push_back(static_cast<std::uint16_t>(0x1234 + 0x0F0F * i));
  std::vector<std::uint8_t> little, big;
  for (auto v : values) {
    little.push_back(static_cast<std::uint8_t>(v & 0xff));
    little.push_back(static_cast<std::uint8_t>(v >> 8));
    big.push_back(static_cast<std::uint8_t>(v >> 8));
    big.push_back(static_cast<std::uint8_t>(v & 0xff));
  }
  Mono8Converter converter;
  Frame le, be;
  REQUIRE(converter.convert(image_of(SourceFormat::mono16_le, width, height, 8, little), le).ok());
  REQUIRE(converter.convert(image_of(SourceFormat::mono16_be, width, height, 8, big), be).ok());
  for (std::size_t i = 0; i < values.size(); ++i) {
    CHECK(le.pixels[i] == values[i] / 256);
    CHECK(be.pixels[i] == values[i] / 256);
  }
}

TEST_CASE("camera: YUYV and UYVY keep the luma samples", "[camera][convert]") {
  const int width = 4, height = 2;
  std::vector<std::uint8_t> yuyv, uyvy;
  std::vector<int> luma_values;
  for (int y = 0; y < height; ++y) {
    for (int pair = 0; pair < width / 2; ++pair) {
      const int y0 = 16 + 40 * y + 10 * pair, y1 = y0 + 5;
      luma_values.push_back(y0);
      luma_values.push_back(y1);
      yuyv.insert(yuyv.end(), {std::uint8_t(y0), 90, std::uint8_t(y1), 200});
      uyvy.insert(uyvy.end(), {90, std::uint8_t(y0), 200, std::uint8_t(y1)});
    }
  }
  Mono8Converter converter;
  Frame a, b;
  REQUIRE(converter.convert(image_of(SourceFormat::yuyv, width, height, 8, yuyv), a).ok());
  REQUIRE(converter.convert(image_of(SourceFormat::uyvy, width, height, 8, uyvy), b).ok());
  for (std::size_t i = 0; i < luma_values.size(); ++i) {
    CHECK(a.pixels[i] == luma_values[i]);
    CHECK(b.pixels[i] == luma_values[i]);
  }
}

TEST_CASE("camera: RGB and BGR become BT.601 luma", "[camera][convert]") {
  const std::vector<std::array<int, 3>> colours{{200, 100, 50}, {10, 250, 30}, {0, 0, 0}, {255, 255, 255}};
  std::vector<std::uint8_t> rgb, bgr;
  for (const auto& c : colours) {
    rgb.insert(rgb.end(), {std::uint8_t(c[0]), std::uint8_t(c[1]), std::uint8_t(c[2])});
    bgr.insert(bgr.end(), {std::uint8_t(c[2]), std::uint8_t(c[1]), std::uint8_t(c[0])});
  }
  Mono8Converter converter;
  Frame a, b;
  REQUIRE(converter.convert(image_of(SourceFormat::rgb8, 2, 2, 6, rgb), a).ok());
  REQUIRE(converter.convert(image_of(SourceFormat::bgr8, 2, 2, 6, bgr), b).ok());
  for (std::size_t i = 0; i < colours.size(); ++i) {
    const int expected = luma(colours[i][0], colours[i][1], colours[i][2]);
    CHECK(a.pixels[i] == expected);
    CHECK(b.pixels[i] == expected);
  }
}

TEST_CASE("camera: every Bayer pattern is demosaiced with its own colour order", "[camera][convert]") {
  // A colour whose grey differs clearly when red and blue are swapped (124 against 97).
  const int r = 200, g = 100, b = 50;
  const int expected = luma(r, g, b);
  REQUIRE(std::abs(expected - luma(b, g, r)) > 20);
  const std::vector<std::pair<SourceFormat, const char*>> patterns{{SourceFormat::bayer_rggb8, "RGGB"},
                                                                   {SourceFormat::bayer_bggr8, "BGGR"},
                                                                   {SourceFormat::bayer_grbg8, "GRBG"},
                                                                   {SourceFormat::bayer_gbrg8, "GBRG"}};
  for (const auto& [format, pattern] : patterns) {
    INFO(pattern);
    const int size = 8;
    Mono8Converter converter;
    Frame out;
    REQUIRE(converter.convert(image_of(format, size, size, size, mosaic(pattern, size, size, r, g, b)), out)
                .ok());
    // The interior, where every interpolation has all its neighbours.
    for (int y = 2; y < size - 2; ++y)
      for (int x = 2; x < size - 2; ++x) CHECK(out.pixels[y * size + x] == expected);
  }
}

TEST_CASE("camera: MJPEG frames are decoded to grey", "[camera][convert]") {
  // Two flat 8x8-block halves: a JPEG of flat blocks keeps only DC terms, which quality 95
  // quantises by 2, and 8 x (level - 128) is even, so the levels come back exactly.
  cv::Mat grey(16, 16, CV_8UC1, cv::Scalar(40));
  grey(cv::Rect(8, 0, 8, 16)).setTo(220);
  std::vector<std::uint8_t> jpeg;
  REQUIRE(cv::imencode(".jpg", grey, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95}));
  Mono8Converter converter;
  Frame out;
  REQUIRE(converter.convert(image_of(SourceFormat::mjpeg, 16, 16, 0, jpeg), out).ok());
  REQUIRE(out.pixels.size() == 256);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) CHECK(out.pixels[y * 16 + x] == (x < 8 ? 40 : 220));

  SECTION("a colour JPEG gives its luma") {
    cv::Mat colour(16, 16, CV_8UC3, cv::Scalar(50, 100, 200));  // B, G, R
    REQUIRE(cv::imencode(".jpg", colour, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95}));
    REQUIRE(converter.convert(image_of(SourceFormat::mjpeg, 16, 16, 0, jpeg), out).ok());
    for (auto p : out.pixels) CHECK(std::abs(int(p) - luma(200, 100, 50)) <= 1);  // YCbCr rounding
  }
  SECTION("a JPEG of another size than the stream is an error naming both") {
    auto problem = converter.convert(image_of(SourceFormat::mjpeg, 32, 16, 0, jpeg), out);
    REQUIRE_FALSE(problem.ok());
    CHECK_THAT(problem.error_text(), Catch::Contains("16x16") && Catch::Contains("32x16"));
  }
  SECTION("bytes that are no JPEG are an error") {
    std::vector<std::uint8_t> garbage(200, 0x5A);
    auto problem = converter.convert(image_of(SourceFormat::mjpeg, 16, 16, 0, garbage), out);
    REQUIRE_FALSE(problem.ok());
    CHECK_THAT(problem.error_text(), Catch::Contains("could not be decoded"));
  }
}

TEST_CASE("camera: malformed frames are errors that say what is wrong", "[camera][convert]") {
  Mono8Converter converter;
  Frame out;
  std::vector<std::uint8_t> bytes(100);
  auto stride = converter.convert(image_of(SourceFormat::mono16_le, 10, 5, 10, bytes), out);
  REQUIRE_FALSE(stride.ok());
  CHECK_THAT(stride.error_text(), Catch::Contains("stride 10") && Catch::Contains("20"));
  auto short_buffer = converter.convert(image_of(SourceFormat::mono8, 10, 11, 10, bytes), out);
  REQUIRE_FALSE(short_buffer.ok());
  CHECK_THAT(short_buffer.error_text(), Catch::Contains("needs 110 bytes, got 100"));
  auto odd = converter.convert(image_of(SourceFormat::yuyv, 5, 2, 10, bytes), out);
  REQUIRE_FALSE(odd.ok());
  CHECK_THAT(odd.error_text(), Catch::Contains("odd width 5"));
  auto empty = converter.convert(image_of(SourceFormat::mono8, 0, 2, 10, bytes), out);
  REQUIRE_FALSE(empty.ok());
  CHECK_THAT(empty.error_text(), Catch::Contains("0x2"));
}

TEST_CASE("camera: converting frames of one size reuses the frame's buffer", "[camera][convert]") {
  Mono8Converter converter;
  Frame out;
  std::vector<std::uint8_t> rgb(64 * 48 * 3, 77);
  REQUIRE(converter.convert(image_of(SourceFormat::rgb8, 64, 48, 64 * 3, rgb), out).ok());
  const auto* data = out.pixels.data();
  const auto capacity = out.pixels.capacity();
  std::fill(rgb.begin(), rgb.end(), 200);
  REQUIRE(converter.convert(image_of(SourceFormat::rgb8, 64, 48, 64 * 3, rgb), out).ok());
  CHECK(out.pixels.data() == data);
  CHECK(out.pixels.capacity() == capacity);
  CHECK(out.pixels[0] == 200);
}
