// Fixed-capacity stack and heap for hierarchy traversals: no allocation in a query. Hierarchies deeper than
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

namespace orthoset {

/// Fixed-capacity binary min-heap of T by `T::*key` (no allocation in a query); push() needs
/// !full(), pop() and top() need !empty().
template <class T, auto kKey, int kCapacity>
class FixedHeap {
 public:
  bool full() const noexcept { return size_ == kCapacity; }
  bool empty() const noexcept { return size_ == 0; }
  int size() const noexcept { return size_; }
  const T& top() const noexcept { return items_[0]; }
  void push(const T& e) noexcept { rise(size_++, e); }
  // Bottom-up (Floyd): the hole at the root goes down to a leaf along the smaller child, one
  // comparison per level and no branch on it, then the last entry rises from there (usually at
  // once: it came from the bottom).
  T pop() noexcept {
    const T top = items_[0];
    const T last = at(--size_);
    if (size_ == 0) return top;
    int i = 0;
    for (int child = 1; child < size_; child = 2 * i + 1) {
      if (child + 1 < size_) child += static_cast<int>(at(child + 1).*kKey < at(child).*kKey);
      at(i) = at(child);
      i = child;
    }
    rise(i, last);
    return top;
  }

 private:
  // Puts e into the hole at i, moving it up past the larger parents.
  void rise(int i, const T& e) noexcept {
    while (i > 0) {
      const int parent = (i - 1) / 2;
      if (at(parent).*kKey <= e.*kKey) break;
      at(i) = at(parent);
      i = parent;
    }
    at(i) = e;
  }
  T& at(int i) noexcept { return items_[static_cast<size_t>(i)]; }
  std::array<T, kCapacity> items_;
  int size_ = 0;
};

}  // namespace orthoset
