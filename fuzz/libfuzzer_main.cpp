// The libFuzzer entry point of one target, chosen at compile time (fuzz/CMakeLists.txt).
#include <spdlog/spdlog.h>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // The readers log every damaged record they skip: at thousands of inputs a second that is noise,
  // and formatting the messages is still exercised.
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ugvwatch::fuzz::FuzzTarget* const target =
      ugvwatch::fuzz::find_fuzz_target(UGVWATCH_FUZZ_TARGET);
  target->run({data, size});
  return 0;
}
