// The Catch2 main shared by every test executable.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <spdlog/spdlog.h>

int main(int argc, char* argv[]) {
  // Create spdlog's registry and default logger before any test starts a thread: its lazy
  // creation on a first log call would race with the threads of the test that made it.
  spdlog::default_logger_raw();
  return Catch::Session().run(argc, argv);
}

// The ThreadSanitizer suppressions (third-party internals) are in tools/tsan.supp, which
// tools/check passes to every test and to the processes the tests start.
