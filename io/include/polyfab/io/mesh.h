#pragma once
/// @file mesh.h
/// @brief Plain mesh containers: a surface (polygons) or a volume (tetrahedra, hexahedra).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

namespace polyfab::io {

/// @brief The vertex indices of one face of a FaceList: a view, valid until the list changes.
template <class T>
class FaceView {
 public:
  FaceView(T* first, T* last) : mFirst(first), mLast(last) {}
  T* begin() const { return mFirst; }
  T* end() const { return mLast; }
  std::size_t size() const { return static_cast<std::size_t>(mLast - mFirst); }
  bool empty() const { return mFirst == mLast; }
  T& operator[](std::size_t i) const { return mFirst[i]; }
  T& front() const { return *mFirst; }
  T& back() const { return mLast[-1]; }
  operator FaceView<const T>() const { return {mFirst, mLast}; }
  /// A copy of the indices.
  std::vector<int> vector() const { return {mFirst, mLast}; }
  friend bool operator==(FaceView a, const std::vector<int>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }
  friend bool operator!=(FaceView a, const std::vector<int>& b) { return !(a == b); }

 private:
  T* mFirst;
  T* mLast;
};

/// @brief Polygons of any size stored flat: all corners in one array, the end of each face in
///        another. Reading a million faces allocates a few times instead of a million.
///
/// Used like a vector of faces (size(), operator[], range for, push_back of a face); a face is
/// a FaceView. Converts from a vector of index vectors and from a braced list of faces.
class FaceList {
 public:
  using Face = FaceView<int>;
  using ConstFace = FaceView<const int>;

  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = ConstFace;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = ConstFace;
    const_iterator(const FaceList* list, std::size_t i) : mList(list), mIndex(i) {}
    ConstFace operator*() const { return (*mList)[mIndex]; }
    const_iterator& operator++() {
      ++mIndex;
      return *this;
    }
    const_iterator operator+(difference_type n) const {
      return {mList, mIndex + static_cast<std::size_t>(n)};
    }
    difference_type operator-(const const_iterator& o) const {
      return static_cast<difference_type>(mIndex) - static_cast<difference_type>(o.mIndex);
    }
    bool operator==(const const_iterator& o) const { return mIndex == o.mIndex; }
    bool operator!=(const const_iterator& o) const { return mIndex != o.mIndex; }

   private:
    const FaceList* mList;
    std::size_t mIndex;
  };

  FaceList() = default;
  /// The faces whose corners are @a corners and which end where @a ends say (increasing, the
  /// last one corners.size(); else std::invalid_argument).
  FaceList(std::vector<int> corners, std::vector<std::size_t> ends);
  FaceList(std::initializer_list<std::initializer_list<int>> faces) {
    for (const auto& f : faces) push_back(f);
  }
  FaceList(const std::vector<std::vector<int>>& faces) {  // NOLINT: implicit, like a vector
    for (const auto& f : faces) push_back(f.begin(), f.end());
  }

  std::size_t size() const { return mEnds.size(); }
  bool empty() const { return mEnds.empty(); }
  /// Room for @a faces faces of @a corners corners in all.
  void reserve(std::size_t faces, std::size_t corners = 0) {
    mEnds.reserve(faces);
    mCorners.reserve(corners ? corners : 3 * faces);
  }
  void clear() {
    mEnds.clear();
    mCorners.clear();
  }
  /// @a count faces of @a corners corners each, all indices 0 (to be filled through operator[]).
  void assignUniform(std::size_t count, std::size_t corners) {
    mCorners.assign(count * corners, 0);
    mEnds.resize(count);
    for (std::size_t i = 0; i < count; ++i) mEnds[i] = (i + 1) * corners;
  }

  template <class It>
  void push_back(It first, It last) {
    mCorners.insert(mCorners.end(), first, last);
    mEnds.push_back(mCorners.size());
  }
  void push_back(std::initializer_list<int> face) { push_back(face.begin(), face.end()); }
  void push_back(const std::vector<int>& face) { push_back(face.begin(), face.end()); }
  void push_back(ConstFace face) { push_back(face.begin(), face.end()); }
  template <std::size_t N>
  void push_back(const std::array<int, N>& face) {
    push_back(face.begin(), face.end());
  }
  /// Every face of @a other, its indices shifted by @a shift.
  void append(const FaceList& other, int shift = 0) {
    const std::size_t base = mCorners.size();
    for (int v : other.mCorners) mCorners.push_back(v + shift);
    for (std::size_t e : other.mEnds) mEnds.push_back(base + e);
  }

  Face operator[](std::size_t i) {
    return {mCorners.data() + start(i), mCorners.data() + mEnds[i]};
  }
  ConstFace operator[](std::size_t i) const {
    return {mCorners.data() + start(i), mCorners.data() + mEnds[i]};
  }
  Face back() { return (*this)[size() - 1]; }
  ConstFace back() const { return (*this)[size() - 1]; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }

  /// Every face's corners in order, and where each face ends in them.
  const std::vector<int>& corners() const { return mCorners; }
  const std::vector<std::size_t>& ends() const { return mEnds; }
  /// A copy as one index vector per face.
  std::vector<std::vector<int>> vectors() const {
    std::vector<std::vector<int>> out;
    out.reserve(size());
    for (ConstFace f : *this) out.push_back(f.vector());
    return out;
  }

  bool operator==(const FaceList& o) const { return mEnds == o.mEnds && mCorners == o.mCorners; }
  bool operator!=(const FaceList& o) const { return !(*this == o); }

 private:
  std::size_t start(std::size_t i) const { return i ? mEnds[i - 1] : 0; }

  std::vector<int> mCorners;
  std::vector<std::size_t> mEnds;
};

/// @brief What a mesh is made of; decides whether a pair is a surface or a volume pair.
enum class ElementKind { Surface, Tetrahedra, Hexahedra };

/// @brief A mesh as read from a file. Indices are 0-based.
///
/// A surface mesh has only @c faces. A volume mesh has @c tets or @c hexes (never both: mixed
/// volume files are refused) and may carry boundary @c faces as written in its file; polyfab
/// recomputes the boundary from the elements and uses the file's faces only as a hint.
/// Hexahedra use the VTK / MEDIT vertex order (bottom face 0-1-2-3, top face 4-5-6-7).
struct Mesh {
  std::vector<Eigen::Vector3d> points;
  FaceList faces;
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<int, 8>> hexes;
  /// What the reader ignored, one line each ("file:line: what"), e.g. text after the dataset.
  std::vector<std::string> warnings;

  ElementKind kind() const {
    if (!tets.empty()) return ElementKind::Tetrahedra;
    if (!hexes.empty()) return ElementKind::Hexahedra;
    return ElementKind::Surface;
  }
  bool isVolume() const { return kind() != ElementKind::Surface; }
};

/// @brief A triangle surface, the form in which meshes are located, mapped and written.
struct TriMesh {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
};

/// @brief Name of an element kind for reports ("surface", "tetrahedra", "hexahedra").
const char* toString(ElementKind kind);

/// @brief Signed volume enclosed by a closed triangle surface (positive when oriented outward).
double signedVolume(const std::vector<Eigen::Vector3d>& points,
                    const std::vector<std::array<int, 3>>& triangles);

/// @brief Axis-aligned bounding box of a point set; {+inf, -inf} when empty.
std::pair<Eigen::Vector3d, Eigen::Vector3d> boundingBox(const std::vector<Eigen::Vector3d>& points);

}  // namespace polyfab::io
