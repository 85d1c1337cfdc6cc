// The plan's report section and its 3MF.
#include <polyfab/fabrication/plan.h>
#include <polyfab/fabrication/threemf.h>
#include <polyfab/io/error.h>

#include <cmath>
#include <cstdio>

namespace polyfab::fabrication {

namespace {

double round6(double v) { return std::round(v * 1e6) / 1e6; }

nlohmann::ordered_json vec(const Eigen::Vector3d& v) {
  return {round6(v.x()), round6(v.y()), round6(v.z())};
}

nlohmann::ordered_json matrix(const Eigen::Matrix3d& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(vec(m.row(i).transpose()));
  return rows;
}

std::string pieceName(int id) {
  char name[32];
  std::snprintf(name, sizeof name, "piece_%03d", id);
  return name;
}

nlohmann::ordered_json pieceJson(const PlannedPiece& p) {
  nlohmann::ordered_json j;
  j["id"] = p.id;
  j["name"] = pieceName(p.id);
  j["sources"] = p.sources;
  j["cuboids"] = p.cuboids;
  j["volume_mm3"] = round6(p.volume);
  j["thickness_mm"] = round6(p.thickness);
  j["sliver"] = p.sliver;
  if (p.freeDirections != 0x3f) {  // checked: a free merge of several pieces
    static const char* names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    nlohmann::ordered_json along = nlohmann::ordered_json::array();
    for (int d = 0; d < 6; ++d)
      if (p.freeDirections >> d & 1) along.push_back(names[d]);
    j["removable_along"] = along;  // lattice directions it comes out of the rest along
  }
  j["fits"] = p.fits;
  j["obb"] = {{"axes", matrix(p.box.axes)},
              {"min", vec(p.box.lo)},
              {"max", vec(p.box.hi)},
              {"size_mm", vec(p.box.size())},
              {"volume_mm3", round6(p.box.volume())}};
  const Orientation& o = p.orientation;
  j["orientation"] = {{"base", o.base},
                      {"down", vec(o.down)},
                      {"rotation", matrix(o.pose.rotation)},
                      {"translation_mm", vec(o.pose.translation)},
                      {"size_mm", vec(o.size)}};
  j["support"] = {{"faces", o.support.faces},
                  {"area_mm2", round6(o.support.area)},
                  {"volume_mm3", round6(o.support.volume)}};
  j["plate"] = p.plate;
  return j;
}

}  // namespace

nlohmann::ordered_json planJson(const Plan& plan, bool timings) {
  nlohmann::ordered_json j;
  j["printer"] = {{"name", plan.printer.name}, {"size_mm", vec(plan.printer.size)}};
  j["clearance_mm"] = plan.clearance;
  j["usable_mm"] = vec(plan.usable);
  j["mm_per_unit"] = plan.millimetresPerUnit;
  j["merge"] = toString(plan.merge);
  if (plan.merge == MergeMode::Free)
    j["free_merge_rule"] =
        "a merged piece must translate out of the rest along a lattice axis (removable_along)";
  j["pieces_before"] = plan.piecesBefore;
  j["pieces_after"] = plan.pieces.size();
  j["lower_bound"] = plan.lowerBound;
  j["search_nodes"] = plan.searchNodes;
  j["merge_proven_optimal"] = plan.exact;
  j["plates"] = plan.plates;
  j["slivers"] = plan.slivers;
  j["unfitting"] = plan.unfitting;
  double supportArea = 0, supportVolume = 0;
  for (const auto& p : plan.pieces) {
    supportArea += p.orientation.support.area;
    supportVolume += p.orientation.support.volume;
  }
  j["support_area_mm2"] = round6(supportArea);
  j["support_volume_mm3"] = round6(supportVolume);
  j["pose"] = "p_print = rotation * (mm_per_unit * p_model) + translation, on its plate";
  j["pieces"] = nlohmann::ordered_json::array();
  for (const auto& p : plan.pieces) j["pieces"].push_back(pieceJson(p));
  j["assembly"] = nlohmann::ordered_json::array();
  for (const auto& s : plan.assembly) {
    nlohmann::ordered_json step{{"piece", s.piece}, {"touches", nlohmann::ordered_json::array()}};
    for (const auto& [other, area] : s.touches)
      step["touches"].push_back({{"piece", other}, {"area_mm2", round6(area)}});
    j["assembly"].push_back(step);
  }
  if (timings) j["milliseconds"] = std::round(plan.milliseconds * 1000) / 1000;
  return j;
}

Eigen::Vector3d plateOffset(const Plan& plan, int plate) {
  return Eigen::Vector3d(plate * (plan.printer.size.x() + 10), 0, 0);
}

void writePlan3mf(const Plan& plan, const std::string& path) {
  std::vector<ThreeMfObject> objects;
  for (const auto& p : plan.pieces)
    objects.push_back(ThreeMfObject(pieceName(p.id), plan.posedPoints(p.id), p.mesh.triangles)
                          .at(plateOffset(plan, p.plate)));
  write3mf(path, objects);
}

void writePlate3mf(const Plan& plan, int plate, const std::string& path) {
  if (plate < 0 || plate >= plan.plates)
    throw InputError("", 0, "plate " + std::to_string(plate) + " is not a plate of the plan",
                     "give a plate from 0 to " + std::to_string(plan.plates - 1));
  std::vector<ThreeMfObject> objects;
  for (const auto& p : plan.pieces)
    if (p.plate == plate)
      objects.emplace_back(pieceName(p.id), plan.posedPoints(p.id), p.mesh.triangles);
  write3mf(path, objects);
}

}  // namespace polyfab::fabrication
