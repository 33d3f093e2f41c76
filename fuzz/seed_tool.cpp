// For tools/fuzz: lists the targets with their -max_len, and writes the seeds built in code into a
// corpus directory.
//
//   ugvwatch_fuzz_seeds list               one "name max_len" line per target
//   ugvwatch_fuzz_seeds write TARGET DIR   the generated seeds of TARGET as files in DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "fuzz_targets.hpp"

int main(int argc, char** argv) {
  using namespace ugvwatch::fuzz;
  const std::string_view command = argc > 1 ? argv[1] : "";
  if (command == "list" && argc == 2) {
    for (const auto& target : fuzz_targets())
      std::printf("%.*s %zu\n", static_cast<int>(target.name.size()), target.name.data(), target.max_len);
    return 0;
  }
  if (command == "write" && argc == 4) {
    if (find_fuzz_target(argv[2]) == nullptr) {
      std::fprintf(stderr, "ugvwatch_fuzz_seeds: no fuzz target named '%s'\n", argv[2]);
      return 2;
    }
    const std::filesystem::path dir = argv[3];
    std::filesystem::create_directories(dir);
    for (const auto& seed : generated_seeds(argv[2])) {
      std::ofstream out(dir / seed.name, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(seed.bytes.data()),
                static_cast<std::streamsize>(seed.bytes.size()));
      if (!out) {
        std::fprintf(stderr, "ugvwatch_fuzz_seeds: cannot write %s\n", (dir / seed.name).c_str());
        return 1;
      }
    }
    return 0;
  }
  std::fprintf(stderr, "usage: ugvwatch_fuzz_seeds list | write TARGET DIR\n");
  return 2;
}
