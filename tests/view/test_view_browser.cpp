// `ugvwatch view --replay` in a real browser: headless Chromium loads the page served for a
// simulated recording, stepped from the page's controls, and the page's own state (data-points, data-humans, data-seq on <body>,
// docs/view.md) and a screenshot show the scan and a human marker. Skipped, with a message, where
// Chromium is not installed (tools/install-deps installs it).
//
// Cost: one Chromium run (3-6 s on a loaded two-core machine), a 20 s laser recording written in
// about a second, and the viewer's start and stop (1-2 s): 8-15 s in all.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <thread>

#include "chromium.hpp"
#include "support/child_process.hpp"
#include "support/temp_dir.hpp"
#include "web_client.hpp"

namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using ugvwatch::testing::body_attribute;
using ugvwatch::testing::ChildProcess;
using ugvwatch::testing::dump_dom;
using ugvwatch::testing::find_chromium;
using ugvwatch::testing::TempDir;

// Chromium, or a warning that the test is skipped without it.
std::optional<fs::path> chromium_or_skip() {
  auto chromium = find_chromium();
  if (!chromium)
    WARN("chromium not found on PATH: the browser test is skipped (tools/install-deps installs it)");
  return chromium;
}

// A 20 s simulated recording of the outdoor scene under `dir`, with `extra` flags of `ugvwatch sim`.
fs::path write_recording(const TempDir& dir, const std::vector<std::string>& extra) {
  const auto recording = dir.path() / "rec";
  std::vector<std::string> argv{UGVWATCH_CLI_PATH, "sim", "--write-recording", recording.string(),
                                "--seconds",       "20",  "--scene",           "outdoor_moving",
                                "--seed",          "3"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  ChildProcess sim(argv);
  REQUIRE(sim.finish(120s) == 0);
  return recording;
}

// `ugvwatch view --replay REC --paused` on a free loopback port, serving: the test steps it, one
// scan per step, so that what the page is to show is known, whatever the speed of the machine.
class PausedViewer {
 public:
  explicit PausedViewer(const fs::path& recording)
      : process_({UGVWATCH_CLI_PATH, "view", "--replay", recording.string(), "--bind", "127.0.0.1:0",
                  "--paused"}) {
    REQUIRE(process_.wait_for_stdout("/\n", 20s));
    std::smatch match;
    const std::string out = process_.out();
    REQUIRE(std::regex_search(out, match, std::regex("view: (http://127\\.0\\.0\\.1:([0-9]+)/)\n")));
    url_ = match[1].str();
    port_ = static_cast<std::uint16_t>(std::stoi(match[2].str()));
  }
  [[nodiscard]] const std::string& url() const { return url_; }
  [[nodiscard]] std::uint16_t port() const { return port_; }
  int stop() {
    kill(process_.pid(), SIGTERM);
    return process_.finish(20s);
  }

 private:
  ChildProcess process_;
  std::string url_;
  std::uint16_t port_ = 0;
};

}  // namespace

TEST_CASE("ugvwatch view --replay: headless Chromium shows the scan and a human marker", "[view][browser]") {
  const auto chromium = chromium_or_skip();
  if (!chromium) return;
  TempDir dir;
  PausedViewer viewer(write_recording(dir, {}));
  const auto port = viewer.port();

  // Steps until a cycle with a detection datagram, then on until a later one with a human: the
  // page, loaded then, must show that last cycle.
  std::int64_t first_seq = -1;
  std::int64_t shown_seq = -1;
  std::size_t shown_humans = 0;
  {
    ugvwatch::testing::WsClient ws(port);
    REQUIRE(ws.open());
    for (int step = 0; step < 400 && shown_seq < 0; ++step) {
      REQUIRE(ws.write("step"));
      const auto m = ws.read();  // exactly the one cycle the step let through (no camera: no images)
      REQUIRE(m);
      const auto j = nlohmann::json::parse(*m);
      REQUIRE(j["type"] == "cycle");
      CHECK(j["replay"]["paused"] == true);
      if (!j["seq"].is_number()) continue;
      const auto seq = j["seq"].get<std::int64_t>();
      if (first_seq < 0) {
        first_seq = seq;
      } else if (!j["humans"].empty()) {
        CHECK(seq > first_seq);
        shown_seq = seq;
        shown_humans = j["humans"].size();
      }
    }
  }
  REQUIRE(shown_seq > first_seq);

  // One Chromium run gives both the page's own state and a screenshot of it.
  const auto png = dir.path() / "view.png";
  const auto dumped = dump_dom(*chromium, dir.path() / "profile", viewer.url(),
                               {"--window-size=1100,800", "--screenshot=" + png.string()});
  REQUIRE(dumped.exit_status == 0);
  const auto& dom = dumped.dom;
  INFO("DOM: " << dom.substr(0, 600));
  const auto points = body_attribute(dom, "data-points");
  const auto humans = body_attribute(dom, "data-humans");
  const auto seq = body_attribute(dom, "data-seq");
  REQUIRE(points);
  REQUIRE(humans);
  REQUIRE(seq);
  CHECK(*points > 100);
  CHECK(*humans >= 1);
  CHECK(static_cast<std::size_t>(*humans) == shown_humans);
  CHECK(*seq == shown_seq);  // the stream's latest cycle, past the first datagram

  // The screenshot: the scan's points and the ring of a human marker, in pixels.
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  REQUIRE_FALSE(image.empty());
  std::size_t scan_pixels = 0;   // the points' grey (#7d8790) and brighter: not the dark background
  std::size_t marker_pixels = 0;  // a human's ring: green (#4fd18b) or, in the zone, red (#ff5a4f)
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < std::min(image.cols, 740); ++x) {  // the scan canvas, left of the side panel
      const auto& p = image.at<cv::Vec3b>(y, x);           // BGR
      if (std::max({p[0], p[1], p[2]}) > 100) ++scan_pixels;
      const bool green = p[1] > 170 && p[2] < 120 && p[0] > 100 && p[0] < 180;
      const bool red = p[2] > 220 && p[1] < 120 && p[0] < 120;
      if (green || red) ++marker_pixels;
    }
  }
  CHECK(scan_pixels > 400);
  CHECK(marker_pixels > 20);
  CHECK(viewer.stop() == 0);
}

TEST_CASE("ugvwatch view --replay with camera frames: the page draws the frame and the positive windows",
          "[view][browser][camera]") {
  // Cost: a 20 s recording with 10 fps composited frames (about 4 s), the steps, one Chromium run.
  const auto chromium = chromium_or_skip();
  if (!chromium) return;
  TempDir dir;
  PausedViewer viewer(write_recording(dir, {"--camera-fps", "10"}));
  const auto port = viewer.port();

  // One step is one cycle; an image, when one is due, follows its cycle. Steps quickly until a
  // cycle shows positive windows, then slowly (an image is due after 200 ms) until such a cycle
  // comes with the image of its own frame: what the page, loaded then, must draw.
  std::size_t shown_windows = 0;
  {
    ugvwatch::testing::WsClient ws(port);
    REQUIRE(ws.open());
    std::int64_t image_frame = -1;
    bool slow = false;
    for (int step = 0; step < 400 && shown_windows == 0; ++step) {
      if (slow) std::this_thread::sleep_for(250ms);
      REQUIRE(ws.write("step"));
      nlohmann::json cycle;
      while (true) {
        const auto m = ws.read();
        REQUIRE(m);
        auto j = nlohmann::json::parse(*m);
        if (j["type"] == "image") {
          image_frame = j["frame_seq"].get<std::int64_t>();
          continue;
        }
        cycle = std::move(j);
        break;
      }
      if (!cycle["frame"].is_object()) continue;
      std::size_t windows = 0;
      for (const auto& r : cycle["regions"]) windows += r["shown_windows"].size();
      if (windows == 0) continue;
      if (!slow) {
        slow = true;
        continue;
      }
      const auto frame = cycle["frame"]["seq"].get<std::int64_t>();
      if (frame != image_frame) {
        const auto m = ws.read();  // due: 250 ms since the last image, and a new frame
        REQUIRE(m);
        const auto image = nlohmann::json::parse(*m);
        REQUIRE(image["type"] == "image");
        image_frame = image["frame_seq"].get<std::int64_t>();
      }
      if (image_frame == frame) shown_windows = windows;
    }
  }
  REQUIRE(shown_windows > 0);

  const auto dumped = dump_dom(*chromium, dir.path() / "profile", viewer.url());
  REQUIRE(dumped.exit_status == 0);
  const auto& dom = dumped.dom;
  INFO("DOM: " << dom.substr(0, 600));
  const auto windows = body_attribute(dom, "data-windows");
  REQUIRE(windows);
  CHECK(static_cast<std::size_t>(*windows) == shown_windows);
  CHECK(viewer.stop() == 0);
}
