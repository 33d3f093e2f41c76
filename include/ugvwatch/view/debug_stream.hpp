// The daemon's debug stream for `ugvwatch view` (docs/view.md, "A running daemon"): the page's own
// messages, a "cycle" for every processed scan and an "image" now and then, each as one UDP
// datagram to a loopback port where the viewer listens and relays them to its pages.
//
// The pipeline thread pays for the cycle message only (its text, into storage kept across cycles,
// and one non-blocking send). A camera image is a JPEG encoding of some milliseconds, so that
// thread only copies the frame, at most `image_hz` times a second, for a thread of the stream's
// own; while that thread is still busy with the previous image, the frame is skipped (counted).
// Nothing here waits for the viewer: with none listening, or one that reads too slowly, datagrams
// are lost in the kernel, never queued here.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ugvwatch/config/address.hpp"
#include "ugvwatch/frame.hpp"
#include "ugvwatch/output/result.hpp"
#include "ugvwatch/output/udp_sender.hpp"
#include "ugvwatch/view/cycle_message.hpp"
#include "ugvwatch/view/image_pacing.hpp"

namespace ugvwatch::view {

struct DebugStreamOptions {
  config::UdpDestination destination;  // a loopback address (the configuration refuses others)
  double image_hz = 5.0;               // 0: no images
  ImageOptions image;
  ZoneOutline zone;
};

struct DebugStreamStats {
  std::uint64_t cycles_sent = 0;
  std::uint64_t images_sent = 0;
  std::uint64_t too_large = 0;       // messages over a datagram's 65507 bytes, not sent
  std::uint64_t images_skipped = 0;  // frames due while the previous image was still being encoded
  std::uint64_t send_errors = 0;     // the kernel refused, or reported the port unreachable
};

// What a cycle's debug message is made of; valid for the call only.
struct StreamedCycle {
  const pipeline::CycleResult& cycle;
  const output::DetectionMessage& detection;
  std::optional<std::uint64_t> datagram_seq;
  bool tracking = false;
};

class DebugStream {
 public:
  // The largest UDP payload over IPv4: a longer message is not sent.
  static constexpr std::size_t kMaxDatagram = 65507;

  [[nodiscard]] static output::Result<std::unique_ptr<DebugStream>> open(DebugStreamOptions options);
  ~DebugStream();  // joins the image thread
  DebugStream(const DebugStream&) = delete;
  DebugStream& operator=(const DebugStream&) = delete;

  // On the pipeline thread, once per cycle, after its alarm datagram went out.
  void publish(const StreamedCycle& cycle);

  // Any thread.
  [[nodiscard]] DebugStreamStats stats() const;
  [[nodiscard]] const config::UdpDestination& destination() const { return options_.destination; }

 private:
  DebugStream(DebugStreamOptions options, std::unique_ptr<output::UdpSender> cycles,
              std::unique_ptr<output::UdpSender> images);
  void send_cycle(const std::string& message);
  void offer_image(const Frame& frame);
  void run_images();

  DebugStreamOptions options_;
  // Pipeline thread only.
  std::optional<ImagePacing> image_pacing_;  // none: no images
  std::unique_ptr<output::UdpSender> cycle_sender_;
  std::string text_;

  // The frame handed to the image thread, and whether it is waiting or being encoded.
  std::mutex mutex_;
  std::condition_variable wake_;
  Frame pending_;
  bool image_due_ = false;
  bool encoding_ = false;
  bool stopping_ = false;

  std::atomic<std::uint64_t> cycles_sent_{0};
  std::atomic<std::uint64_t> images_sent_{0};
  std::atomic<std::uint64_t> too_large_{0};
  std::atomic<std::uint64_t> images_skipped_{0};
  std::atomic<std::uint64_t> cycle_errors_{0};
  std::atomic<std::uint64_t> image_errors_{0};

  std::unique_ptr<output::UdpSender> image_sender_;  // image thread only
  std::thread image_thread_;                         // last: started when the rest is ready
};

}  // namespace ugvwatch::view
