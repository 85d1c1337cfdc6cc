#pragma once
// Handwritten output folders of `polyfab decompose` for the render tests: boxes as OBJ groups
// (`g piece_NNN`, `g piece_NNN_interface`, `g cuboid_NNN`) and a report.json naming the model.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "test_common.h"

namespace polyfab::test {

/// One axis-aligned box of an OBJ file, in group @a group.
struct ObjBox {
  Eigen::Vector3d lo, hi;
  std::string group;
  /// Faces (0 -x, 1 +x, 2 -y, 3 +y, 4 -z, 5 +z) written into group `<group>_interface` instead.
  std::vector<int> interfaceFaces = {};
};

/// OBJ text of @a boxes: quads, each box's faces after its `g` line(s).
inline std::string objText(const std::vector<ObjBox>& boxes) {
  static const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  std::string text = "# test boxes\n";
  int base = 1;
  for (const auto& b : boxes) {
    for (int c = 0; c < 8; ++c)
      text += "v " + std::to_string(c & 1 ? b.hi.x() : b.lo.x()) + " " +
              std::to_string(c & 2 ? b.hi.y() : b.lo.y()) + " " +
              std::to_string(c & 4 ? b.hi.z() : b.lo.z()) + "\n";
    for (int f = 0; f < 6; ++f) {
      bool cut = false;
      for (int i : b.interfaceFaces) cut = cut || i == f;
      text += "g " + b.group + (cut ? "_interface" : "") + "\nf";
      for (int k : quads[f]) text += " " + std::to_string(base + k);
      text += "\n";
    }
    base += 8;
  }
  return text;
}

/// A complete folder: two unit cubes side by side (pieces 0 and 1, their touching faces
/// interfaces), the same moved apart, their two cuboids, a model (the union box) and the report.
inline void writeTwoCubeFolder(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::vector<ObjBox> pieces = {{{0, 0, 0}, {1, 1, 1}, "piece_000", {1}},
                                      {{1, 0, 0}, {2, 1, 1}, "piece_001", {0}}};
  std::vector<ObjBox> exploded = pieces;
  exploded[1].lo.x() += 0.5, exploded[1].hi.x() += 0.5;
  writeText(dir / "pieces.obj", objText(pieces));
  writeText(dir / "exploded.obj", objText(exploded));
  writeText(dir / "cuboids.obj",
            objText({{{0, 0, 0}, {1, 1, 1}, "cuboid_000"}, {{1, 0, 0}, {2, 1, 1}, "cuboid_001"}}));
  writeText(dir / "model.obj", objText({{{0, 0, 0}, {2, 1, 1}, "model"}}));
  writeText(dir / "report.json",
            "{\"model\": \"model.obj\", \"polycube\": \"cuboids.obj\",\n"
            " \"pieces\": [{\"id\": 0, \"file\": \"pieces.obj\"}, "
            "{\"id\": 1, \"file\": \"pieces.obj\"}]}\n");
}

}  // namespace polyfab::test
