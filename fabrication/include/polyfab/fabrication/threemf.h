#pragma once
/// @file threemf.h
/// @brief Write (and read back) the print plan's 3MF with lib3mf 1.8: one named mesh object per
///        piece, type model, each with one build item that translates it onto its plate.

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace polyfab::fabrication {

/// @brief One object of the 3MF and its build item.
///
/// Not an aggregate on purpose: brace-initialising the translation with an explicit {} would
/// value-initialise the Eigen vector through its default constructor, which leaves it
/// uninitialised (the member's own default only applies when it is omitted). The constructors
/// always set it: zero, or the given vector through at().
struct ThreeMfObject {
  std::string name;                           ///< e.g. "piece_007"
  std::vector<Eigen::Vector3d> points;        ///< mm, stored as float
  std::vector<std::array<int, 3>> triangles;  ///< outward
  Eigen::Vector3d translation;                ///< of the build item (stored as float)

  /// An empty object at the origin.
  ThreeMfObject() : translation(Eigen::Vector3d::Zero()) {}
  /// A mesh whose build item is at the origin (see at()).
  ThreeMfObject(std::string objectName, std::vector<Eigen::Vector3d> objectPoints,
                std::vector<std::array<int, 3>> objectTriangles)
      : name(std::move(objectName)),
        points(std::move(objectPoints)),
        triangles(std::move(objectTriangles)),
        translation(Eigen::Vector3d::Zero()) {}
  /// Move the build item to @a offset.
  ThreeMfObject& at(const Eigen::Vector3d& offset) {
    translation = offset;
    return *this;
  }
};

/// @brief The lib3mf interface version, e.g. "1.8.1".
std::string lib3mfVersion();

/// @brief Write @a objects to @a path (millimetre units), atomically (a temporary file renamed).
/// @throw IoError when lib3mf fails or the file cannot be written.
void write3mf(const std::string& path, const std::vector<ThreeMfObject>& objects);

/// @brief Read the build items of a 3MF: per item its mesh object's name, vertices and triangles
///        and the item's translation (a read-back check of write3mf()).
/// @throw IoError when lib3mf cannot read the file.
std::vector<ThreeMfObject> read3mf(const std::string& path);

}  // namespace polyfab::fabrication
