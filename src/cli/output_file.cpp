#include "output_file.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>

namespace ugvwatch::cli {

bool write_out_file(std::string_view program, const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) {
    std::cerr << program << ": --out " << path << ": cannot be written\n";
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

}  // namespace ugvwatch::cli
