// Every fuzz target over its seed corpus (the files in fuzz/corpus/<target>, regressions included,
// and the seeds built in code), without libFuzzer: the corpus is checked in every build, sanitizer
// builds included, and a bug once found stays fixed.
#include <spdlog/spdlog.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz_targets.hpp"

namespace ugvwatch::fuzz {
namespace {

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void replay_corpus(std::string_view name) {
  // Damaged inputs are the point here; the warnings the readers log for them would bury the output.
  const auto level = spdlog::get_level();
  spdlog::set_level(spdlog::level::off);
  struct RestoreLevel {
    spdlog::level::level_enum level;
    ~RestoreLevel() { spdlog::set_level(level); }
  } restore{level};
  const FuzzTarget* target = find_fuzz_target(name);
  REQUIRE(target != nullptr);
  std::vector<Seed> inputs = generated_seeds(name);
  const auto dir = std::filesystem::path(UGVWATCH_SOURCE_DIR) / "fuzz" / "corpus" / std::string(name);
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file())
        inputs.push_back({entry.path().filename().string(), read_bytes(entry.path())});
  REQUIRE(inputs.size() >= 3);  // every target has a corpus worth the name
  for (const auto& input : inputs) {
    INFO("corpus input " << input.name << " (" << input.bytes.size() << " bytes)");
    REQUIRE(input.bytes.size() <= std::max<std::size_t>(target->max_len, 16384));
    CHECK_NOTHROW(target->run(input.bytes));
    // libFuzzer feeds prefixes of seeds too; a cut at any point is a likely input.
    CHECK_NOTHROW(target->run(std::span(input.bytes).first(input.bytes.size() / 2)));
  }
}

}  // namespace

TEST_CASE("fuzz_corpus: scan_stream") {
  replay_corpus("scan_stream");
}
TEST_CASE("fuzz_corpus: scip_replies") {
  replay_corpus("scip_replies");
}
TEST_CASE("fuzz_corpus: recording") {
  replay_corpus("recording");
}
TEST_CASE("fuzz_corpus: config") {
  replay_corpus("config");
}
TEST_CASE("fuzz_corpus: datagram") {
  replay_corpus("datagram");
}

TEST_CASE("fuzz_corpus: every target is replayed") {
  // A target added to the list without a TEST_CASE above would go unchecked.
  CHECK(fuzz_targets().size() == 5);
}

}  // namespace ugvwatch::fuzz
