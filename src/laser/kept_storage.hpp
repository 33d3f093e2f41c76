// Resizing a vector of elements that own buffers (clusters, detections) without giving the
// buffers back to the allocator: what the laser path drops when a scan has fewer clusters is kept
// aside and handed out again when a later scan has more, so that after warm-up a scan's clusters
// cost no allocation (docs/design.md, "Memory").
#pragma once

#include <utility>
#include <vector>

namespace ugvwatch::laser {

// The most clusters a scan of `beams` readings can have: each has at least `min_points`.
constexpr std::size_t max_clusters(std::size_t beams, std::size_t min_points) {
  return beams / (min_points == 0 ? 1 : min_points) + 1;
}

// Makes room for `count` elements between `items` and `spare`, the new ones made ready by
// `prepare` (their buffers reserved for the largest cluster a scan can have). Done once per scan
// size: reserved pages that are never written cost address space, not memory.
template <typename T, typename Prepare>
void prepare_storage(std::vector<T>& items, std::vector<T>& spare, std::size_t count, Prepare prepare) {
  items.reserve(count);
  spare.reserve(count);
  for (T& item : items) prepare(item);
  for (T& item : spare) prepare(item);
  while (items.size() + spare.size() < count) {
    spare.emplace_back();
    prepare(spare.back());
  }
}

template <typename T>
void resize_keeping_storage(std::vector<T>& items, std::size_t count, std::vector<T>& spare) {
  while (items.size() > count) {
    spare.push_back(std::move(items.back()));
    items.pop_back();
  }
  while (items.size() < count) {
    if (spare.empty()) {
      items.emplace_back();
    } else {
      items.push_back(std::move(spare.back()));
      spare.pop_back();
    }
  }
}

}  // namespace ugvwatch::laser
