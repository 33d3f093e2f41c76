// A GigE Vision camera on a local interface that shows a simulated scene: Aravis' fake camera
// (the protocol side: discovery, GVCP registers, GVSP streaming) with its test pattern replaced by
// semi-synthetic frames of the scene. The daemon reaches it through its real Aravis backend, so a
// demo or a test exercises the same code path as a camera on the vehicle.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

namespace ugvwatch::sim {

class FakeGigECamera {
 public:
  // Serves frames of `scene` on `interface_address` (an address or interface name, e.g.
  // "127.0.0.1"); the scene time of a frame is `scene_start_ns` plus the CLOCK_REALTIME elapsed
  // since `epoch_realtime_ns`, so that it matches a simulated laser started at that instant.
  // Throws std::runtime_error when Aravis cannot serve on the interface.
  FakeGigECamera(const std::string& interface_address, std::unique_ptr<SceneSimulator> scene,
                 std::shared_ptr<const SceneFrameRenderer> renderer, std::int64_t epoch_realtime_ns,
                 std::int64_t scene_start_ns = 0);
  ~FakeGigECamera();
  FakeGigECamera(const FakeGigECamera&) = delete;
  FakeGigECamera& operator=(const FakeGigECamera&) = delete;

  [[nodiscard]] std::string serial_number() const;
  [[nodiscard]] std::uint64_t frames_rendered() const;
  // Frames whose size or pixel format the renderer cannot fill (left as Aravis drew them).
  [[nodiscard]] std::uint64_t frames_skipped() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ugvwatch::sim
