// Writing a subcommand's result file (--out), with the error message every subcommand gives.
#pragma once

#include <string>
#include <string_view>

namespace ugvwatch::cli {

// Writes `text` to `path` and prints "wrote PATH"; on failure prints "PROGRAM: --out PATH: cannot
// be written" to stderr and returns false.
bool write_out_file(std::string_view program, const std::string& path, const std::string& text);

}  // namespace ugvwatch::cli
