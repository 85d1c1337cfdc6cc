#pragma once
// Items grouped per key in one array (compressed rows), built by counting: the stages' vertex ->
// triangles, vertex -> fragments and edge-bucket tables (not part of the public API).
//
//   Rows<int> around;
//   around.build(vertexCount, [&](auto&& put) { for (t ...) for (int v : T[t]) put(v, t); });
//   for (int t : around[v]) ...          // the items of key v, in the order they were put
//
// build() calls its argument twice with the same pairs: once to count, once to fill.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace polyfab::detail {

template <class T>
class Rows {
 public:
  struct Row {
    const T *b, *e;
    const T* begin() const { return b; }
    const T* end() const { return e; }
    std::size_t size() const { return std::size_t(e - b); }
    bool empty() const { return b == e; }
  };

  /// Rows of keys 0 .. @a n - 1 from the (key, item) pairs @a each passes to its argument.
  template <class Each>
  void build(std::size_t n, Each&& each) {
    mFirst.assign(n + 1, 0);
    each([&](std::size_t key, const T&) { ++mFirst[key + 1]; });
    for (std::size_t k = 0; k < n; ++k) mFirst[k + 1] += mFirst[k];
    mItems.resize(mFirst.back());
    std::vector<std::size_t> fill(mFirst.begin(), mFirst.end() - 1);
    each([&](std::size_t key, const T& item) { mItems[fill[key]++] = item; });
  }

  std::size_t keys() const { return mFirst.size() - 1; }
  Row operator[](std::size_t key) const {
    return {mItems.data() + mFirst[key], mItems.data() + mFirst[key + 1]};
  }

  /// Sorts the items of one key (callers may sort rows in parallel).
  void sortRow(std::size_t key) {
    std::sort(mItems.begin() + std::ptrdiff_t(mFirst[key]),
              mItems.begin() + std::ptrdiff_t(mFirst[key + 1]));
  }
  /// Sorts each row and drops repeats within it.
  void makeUnique() {
    std::size_t out = 0;
    for (std::size_t k = 0; k + 1 < mFirst.size(); ++k) {
      const auto b = mItems.begin() + std::ptrdiff_t(mFirst[k]);
      auto e = mItems.begin() + std::ptrdiff_t(mFirst[k + 1]);
      std::sort(b, e);
      e = std::unique(b, e);
      mFirst[k] = out;
      for (auto it = b; it != e; ++it) mItems[out++] = *it;
    }
    mFirst.back() = out;
    mItems.resize(out);
  }

 private:
  std::vector<std::size_t> mFirst{0};
  std::vector<T> mItems;
};

}  // namespace polyfab::detail
