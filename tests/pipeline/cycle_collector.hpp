// A pipeline sink that keeps every cycle it is given, for tests that look at them from another
// thread while the pipeline runs.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ugvwatch/pipeline/pipeline.hpp"

namespace ugvwatch::testing {

class CycleCollector final : public pipeline::CycleSink {
 public:
  CycleCollector() = default;
  // A sink that throws on the cycle of scan `seq` instead of keeping it: a sink that fails.
  explicit CycleCollector(std::uint64_t fail_on_seq) : fail_on_seq_(fail_on_seq) {}

  void on_cycle(const pipeline::CycleResult& r) override {
    if (r.scan_seq == fail_on_seq_) throw std::runtime_error("sink failed");
    std::lock_guard lock(mutex_);
    cycles_.push_back(r);
  }
  [[nodiscard]] std::vector<pipeline::CycleResult> cycles() const {
    std::lock_guard lock(mutex_);
    return cycles_;
  }
  [[nodiscard]] std::vector<std::uint64_t> seqs() const {
    std::lock_guard lock(mutex_);
    std::vector<std::uint64_t> out;
    out.reserve(cycles_.size());
    for (const auto& c : cycles_) out.push_back(c.scan_seq);
    return out;
  }
  [[nodiscard]] std::size_t count() const {
    std::lock_guard lock(mutex_);
    return cycles_.size();
  }

 private:
  std::optional<std::uint64_t> fail_on_seq_;
  mutable std::mutex mutex_;
  std::vector<pipeline::CycleResult> cycles_;
};

}  // namespace ugvwatch::testing
