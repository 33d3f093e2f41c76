// The "cycle" and "image" messages of docs/view.md, read back as JSON.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "base64_decode.hpp"
#include "ugvwatch/view/cycle_message.hpp"

namespace {
using nlohmann::json;
namespace view = ugvwatch::view;

// Five readings at 0.25° steps around straight ahead, the middle one an error code.
ugvwatch::Scan five_readings() {
  ugvwatch::Scan scan;
  scan.seq = 41;
  scan.host_ns = 1'765'700'000'000'000'000;
  scan.geometry.first_step = 0;
  scan.geometry.angle_increment_rad = std::numbers::pi / 720.0;
  scan.geometry.angle_of_step0_rad = -2 * scan.geometry.angle_increment_rad;
  scan.geometry.min_range_mm = 23;
  scan.geometry.max_range_mm = 60000;
  scan.ranges_mm = {5000, 5000, 7, 5000, 5000};
  return scan;
}
}  // namespace

TEST_CASE("cycle message carries the scan points, clusters, humans, zone and regions", "[view][message]") {
  const auto scan = five_readings();
  std::vector<ugvwatch::laser::LaserDetection> detections(1);
  detections[0].cluster.points = {{4.99, 0.04}, {4.99, 0.02}};
  std::vector<ugvwatch::pipeline::CameraRegion> regions(1);
  regions[0] = {true, 300, 100, 64, 128, true, 12, 9};
  regions[0].shown_windows[0] = {302, 101, 64, 128};
  regions[0].shown_windows[1] = {306, 99, 70, 140};
  regions[0].shown_count = 2;
  ugvwatch::Frame frame;
  frame.seq = 7;
  frame.width = 752;
  frame.height = 480;

  ugvwatch::pipeline::CycleResult cycle;
  cycle.scan_seq = scan.seq;
  cycle.stamp_ns = scan.host_ns;
  cycle.alarm = true;
  cycle.clusters.resize(1);
  cycle.clusters[0].x = 4.99;
  cycle.clusters[0].y = 0.03;
  cycle.clusters[0].p_laser = 0.8;
  cycle.clusters[0].p_camera = 0.9;
  cycle.clusters[0].p = 0.85;
  cycle.clusters[0].human = true;
  cycle.scan = &scan;
  cycle.frame = &frame;
  cycle.detections = detections;
  cycle.regions = regions;

  ugvwatch::output::DetectionMessage detection;
  detection.fusion = "mean";
  ugvwatch::output::HumanReport h;
  h.id = 3;
  h.x = 4.99;
  h.y = 0.03;
  h.p = 0.85;
  h.p_laser = 0.8;
  h.p_camera = 0.9;
  h.vx = 0.5;
  h.vy = -0.25;
  detection.humans.push_back(h);

  std::string text;
  view::cycle_message({cycle, detection, 1234, true, {0, 10, -5, 5}, view::ReplayState{true, 0.5}}, text);
  const auto m = json::parse(text);
  CHECK(m["type"] == "cycle");
  CHECK(m["seq"] == 1234);
  CHECK(m["scan_seq"] == 41);
  CHECK(m["stamp_ns"] == scan.host_ns);
  CHECK(m["alarm"] == true);
  CHECK(m["tracking"] == true);

  // Four valid readings, as flat x, y pairs; x forward (REP-103), the first one to the right.
  const auto& points = m["points"];
  REQUIRE(points.size() == 8);
  for (std::size_t i = 0; i < 8; i += 2) CHECK(points[i].get<double>() == Approx(5.0).margin(0.01));
  CHECK(points[1].get<double>() < 0);
  CHECK(points[7].get<double>() > 0);

  REQUIRE(m["clusters"].size() == 1);
  CHECK(m["clusters"][0]["p_laser"].get<double>() == Approx(0.8));
  CHECK(m["clusters"][0]["human"] == true);
  CHECK(m["clusters"][0]["points"].size() == 4);

  REQUIRE(m["humans"].size() == 1);
  const auto& human = m["humans"][0];
  CHECK(human["id"] == 3);
  CHECK(human["vx"].get<double>() == Approx(0.5));
  CHECK(human["vy"].get<double>() == Approx(-0.25));
  CHECK(human["p_camera"].get<double>() == Approx(0.9));
  CHECK(human["in_zone"] == true);

  CHECK(m["zone"]["x_max"].get<double>() == 10.0);
  CHECK(m["frame"]["width"] == 752);
  REQUIRE(m["regions"].size() == 1);
  CHECK(m["regions"][0]["cluster"] == 0);
  CHECK(m["regions"][0]["w"] == 64);
  CHECK(m["regions"][0]["positive_windows"] == 9);
  CHECK(m["regions"][0]["shown_windows"] == json::parse("[[302,101,64,128],[306,99,70,140]]"));
  CHECK(m["replay"]["paused"] == true);
  CHECK(m["replay"]["speed"].get<double>() == 0.5);
}

TEST_CASE("cycle message without a datagram, frame, humans or replay has nulls and empty lists", "[view][message]") {
  const auto scan = five_readings();
  ugvwatch::pipeline::CycleResult cycle;
  cycle.scan = &scan;
  ugvwatch::output::DetectionMessage detection;
  detection.fusion = "max";
  // A non-finite value would make the text invalid JSON.
  cycle.clusters.resize(1);
  cycle.clusters[0].p_laser = std::nan("");
  std::string text = "left over";
  view::cycle_message({cycle, detection, std::nullopt, false, {}, std::nullopt}, text);
  const auto m = json::parse(text);
  CHECK(m["seq"].is_null());
  CHECK(m["frame"].is_null());
  CHECK(m["replay"].is_null());
  CHECK(m["humans"].empty());
  CHECK(m["regions"].empty());
  CHECK(m["clusters"][0]["p_laser"] == 0.0);
  CHECK(m["clusters"][0]["p_camera"].is_null());
  CHECK(m["clusters"][0]["points"].empty());  // no detections to take them from
}

TEST_CASE("base64 is RFC 4648's", "[view][message]") {
  const auto b64 = [](std::string_view s) {
    return view::base64(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  };
  CHECK(b64("") == "");
  CHECK(b64("f") == "Zg==");
  CHECK(b64("fo") == "Zm8=");
  CHECK(b64("foo") == "Zm9v");
  CHECK(b64("foobar") == "Zm9vYmFy");
  CHECK(b64("\xff\xfe") == "//4=");
}

TEST_CASE("image message is a small JPEG of the frame, with the frame's own size", "[view][message]") {
  ugvwatch::Frame frame;
  frame.seq = 9;
  frame.width = 752;
  frame.height = 480;
  frame.stride = 760;  // rows padded: the stride is honoured
  frame.pixels.assign(static_cast<std::size_t>(frame.stride) * frame.height, 0);
  for (int y = 100; y < 300; ++y)
    for (int x = 200; x < 400; ++x) frame.pixels[static_cast<std::size_t>(y * frame.stride + x)] = 255;
  const auto m = json::parse(view::image_message(frame));
  CHECK(m["type"] == "image");
  CHECK(m["frame_seq"] == 9);
  CHECK(m["width"] == 752);
  CHECK(m["height"] == 480);
  const auto text = m["jpeg"].get<std::string>();
  CHECK(text.size() < 40'000);

  // Decoded: 320 wide, the bright square where it was, scaled.
  const cv::Mat image = cv::imdecode(ugvwatch::testing::base64_decode(text), cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(image.empty());
  CHECK(image.cols == 320);
  CHECK(image.rows == 204);
  CHECK(image.at<std::uint8_t>(85, 127) > 200);
  CHECK(image.at<std::uint8_t>(20, 20) < 50);
}
