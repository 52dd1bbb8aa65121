#pragma once
// The page's files, embedded at build time (framework/web/embed_page.cmake).
#include <cstddef>
#include <string_view>

namespace pdrnav::web {
struct PageAsset {
  const char* path;  // "/index.html", ...
  const char* type;  // Content-Type
  std::string_view body;
};
extern const PageAsset kPageAssets[];
extern const std::size_t kPageAssetCount;
}  // namespace pdrnav::web
