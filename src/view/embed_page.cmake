# Writes OUTPUT, a C++ file holding the page's files (FILES, in src/view/page/) as string
# literals, so that the binary serves them with nothing to install and no build step but CMake's.
set(entries "")
set(literals "")
set(index 0)
foreach(file ${FILES})
  get_filename_component(name ${file} NAME)
  get_filename_component(ext ${file} EXT)
  file(READ ${file} content)
  string(FIND "${content}" ")ugvwatch_page\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${file} contains the literal's delimiter")
  endif()
  if(ext STREQUAL ".html")
    set(type "text/html; charset=utf-8")
  elseif(ext STREQUAL ".js")
    set(type "text/javascript; charset=utf-8")
  elseif(ext STREQUAL ".css")
    set(type "text/css; charset=utf-8")
  else()
    set(type "application/octet-stream")
  endif()
  if(name STREQUAL "index.html")
    set(path "/")
  else()
    set(path "/${name}")
  endif()
  string(APPEND literals "constexpr char asset_${index}[] = R\"ugvwatch_page(${content})ugvwatch_page\";\n")
  string(APPEND entries "    {\"${path}\", \"${type}\", {asset_${index}, sizeof(asset_${index}) - 1}},\n")
  if(name STREQUAL "index.html")
    string(APPEND entries "    {\"/index.html\", \"${type}\", {asset_${index}, sizeof(asset_${index}) - 1}},\n")
  endif()
  math(EXPR index "${index} + 1")
endforeach()
file(WRITE ${OUTPUT}.tmp "// Generated from src/view/page/ by src/view/embed_page.cmake: edit those files, not this one.
#include \"page_assets.hpp\"



namespace ugvwatch::view {

namespace {
${literals}
constexpr PageAsset assets[] = {
${entries}};
}  // namespace

const PageAsset* find_page_asset(std::string_view path) {
  for (const auto& a : assets) {
    if (a.path == path) return &a;
  }
  return nullptr;
}

}  // namespace ugvwatch::view
")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
