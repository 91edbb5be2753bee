// Fixed-capacity stack for hierarchy traversals: no allocation in a query. Hierarchies deeper than
// kTraversalStackDepth / 2 are refused at build time, so a traversal never overflows it (each pop
// pushes at most two entries, one level deeper).
#pragma once

#include <array>
#include <cstddef>

namespace orthoset {

inline constexpr int kTraversalStackDepth = 256;

template <class T>
class TraversalStack {
 public:
  void push(const T& v) noexcept { items_[size_++] = v; }
  T pop() noexcept { return items_[--size_]; }
  bool empty() const noexcept { return size_ == 0; }

 private:
  std::array<T, kTraversalStackDepth> items_{};
  size_t size_ = 0;
};

}  // namespace orthoset
