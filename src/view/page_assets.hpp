// The page's files, compiled into the binary (generated from src/view/page/ at build time).
#pragma once

#include <string_view>

namespace ugvwatch::view {

struct PageAsset {
  std::string_view path;  // as requested: "/", "/view.js", ...
  std::string_view content_type;
  std::string_view body;
};

// The asset served at `path`, or nullptr.
[[nodiscard]] const PageAsset* find_page_asset(std::string_view path);

}  // namespace ugvwatch::view
