// report.json: what a run found, stage by stage.
#include <polyfab/vdbcore/version.h>

#include <cmath>
#include <filesystem>

#include "report_json.h"

namespace polyfab::detail {

namespace {

using Json = nlohmann::ordered_json;

Json vec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
Json ivec(const Eigen::Vector3i& v) { return {v[0], v[1], v[2]}; }

Json pairJson(const vdbcore::MeshPair& pair) {
  const auto& r = pair.report;
  auto [mlo, mhi] = io::boundingBox(pair.modelPoints);
  auto [plo, phi] = io::boundingBox(pair.polycubePoints);
  return {{"model", pair.modelPath},
          {"polycube", pair.polycubePath},
          {"kind", io::toString(r.kind)},
          {"vertices", r.vertexCount},
          {"elements", r.elementCount},
          {"boundary_triangles", r.boundaryTriangles},
          {"genus", r.genus},
          {"components", r.components},
          {"flipped", r.flipped},
          {"model_mirrored", r.modelMirrored},
          {"model_volume", r.modelVolume},
          {"polycube_volume", r.polycubeVolume},
          {"model_bbox", {{"min", vec(mlo)}, {"max", vec(mhi)}}},
          {"polycube_bbox", {{"min", vec(plo)}, {"max", vec(phi)}}}};
}

Json latticeJson(const Result& r) {
  const vdbcore::SnappedPolycube& s = r.polycube;
  auto [lo, hi] = io::boundingBox(r.pair.polycubePoints);
  const double longest = (hi - lo).maxCoeff();
  Json planes = Json::object();
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Json list = Json::array();
    for (const auto& p : s.planes[a])
      list.push_back({{"coordinate", p.coordinate}, {"lattice", p.lattice}, {"charts", p.charts}});
    planes[names[a]] = list;
  }
  const Eigen::Vector3i cells = r.lattice.max() - r.lattice.min();
  return {{"resolution", s.resolution},
          {"scale", s.scale},
          {"offset", vec(s.offset)},
          {"auto", s.autoScale},
          {"charts", s.charts},
          {"planes_before", {s.planesBefore[0], s.planesBefore[1], s.planesBefore[2]}},
          {"planes", {s.planes[0].size(), s.planes[1].size(), s.planes[2].size()}},
          {"plane_list", planes},
          {"max_deviation", s.maxDeviation},
          {"max_deviation_relative", longest > 0 ? s.maxDeviation / longest : 0.0},
          {"worst_face", s.worstFace + 1},
          {"max_displacement_lattice", s.maxDisplacement},
          {"max_displacement", s.maxDisplacement / s.scale},
          {"worst_vertex", s.worstVertex + 1},
          {"folded_triangles", s.foldedTriangles},  // facing against their sheet (snap.h)
          {"folded_area", s.foldedArea},
          {"cells", ivec(cells)},
          {"active_voxels", r.lattice.activeVoxelCount()},
          {"leaves", r.lattice.leafCount()},
          {"tiles", r.lattice.tileCount()},
          {"grid_bytes", r.lattice.memoryBytes()}};
}

void addEdges(Json& report, const Result& r) {
  std::size_t concave = 0, touching = 0;
  Json touches = Json::array();
  for (const auto& e : r.concaveEdges) {
    if (!e.nonManifold()) {
      concave += std::size_t(e.length);
      continue;
    }
    touching += std::size_t(e.length);
    if (touches.size() < 20)
      touches.push_back({{"axis", std::string(1, "xyz"[e.axis])},
                         {"lattice", ivec(e.position)},
                         {"length", e.length}});
  }
  report["concave_edges"] = concave;
  report["self_touching_edges"] = touching;
  report["self_touching"] = touches;
}

/// A piece's entry as its cuboids make it: their lattice box, cells, and internal when all are.
Json cuboidsEntry(const sweep::Decomposition& d, int id, const std::vector<int>& cuboids) {
  Eigen::Vector3i lo = Eigen::Vector3i::Zero(), hi = Eigen::Vector3i::Zero();
  std::uint64_t cells = 0;
  bool internal = true;
  for (std::size_t i = 0; i < cuboids.size(); ++i) {
    const sweep::Cuboid& c = d.cuboids[std::size_t(cuboids[i])];
    lo = i == 0 ? c.min : Eigen::Vector3i(lo.cwiseMin(c.min));
    hi = i == 0 ? c.max : Eigen::Vector3i(hi.cwiseMax(c.max));
    cells += c.volume();
    internal = internal && c.internal;
  }
  return {{"id", id},
          {"cuboids", cuboids},
          {"box", {{"min", ivec(lo)}, {"max", ivec(hi)}}},
          {"cells", cells},
          {"internal", internal}};
}

void addCuboids(Json& report, const sweep::Decomposition& d) {
  report["counts"] = {
      {"pieces", d.cuboids.size()},
      {"surface", d.surfaceCount()},
      {"internal", d.internalCount()},
      {"cuboids", d.cuboids.size()},
      {"concave_edges", d.concaveEdgeCount},
      {"self_touching_edges", d.nonManifoldEdgeCount},
      {"cut_regions", d.cutRegions},
      {"cut_planes", {d.cutPlanes[0].size(), d.cutPlanes[1].size(), d.cutPlanes[2].size()}}};
  Json pieces = Json::array();
  for (const auto& c : d.cuboids) pieces.push_back(cuboidsEntry(d, c.id, {c.id}));
  report["pieces"] = pieces;
  Json adjacency = Json::array();
  for (const auto& a : d.adjacency)
    adjacency.push_back({{"a", a.a},
                         {"b", a.b},
                         {"axis", std::string(1, "xyz"[a.axis])},
                         {"min", ivec(a.min)},
                         {"max", ivec(a.max)}});
  report["adjacency"] = adjacency;
}

void addPieces(Json& report, const Result& r) {
  double volume = 0;
  std::size_t balls = 0, skin = 0, interface = 0;
  // One entry per mapped piece (several cuboids where the mapping merged them).
  Json list = Json::array();
  for (std::size_t i = 0; i < r.pieces.size(); ++i) {
    const Piece& piece = r.pieces[i];
    const mapping::PieceMesh& mapped = r.mapped.pieces[i];
    const mapping::PieceCheck& check = piece.check;
    volume += piece.volume;
    balls += check.isBall();
    skin += mapped.skinFaces;
    interface += mapped.interfaceFaces;
    Json entry = cuboidsEntry(r.decomposition, piece.id, piece.cuboids);
    entry["model_bbox"] = {{"min", vec(piece.bboxMin)}, {"max", vec(piece.bboxMax)}};
    entry["volume"] = piece.volume;
    entry["faces"] = {{"skin", mapped.skinFaces}, {"interface", mapped.interfaceFaces}};
    std::size_t skinTriangles = 0;
    for (mapping::FaceTag tag : piece.tags) skinTriangles += tag == mapping::FaceTag::Skin;
    entry["skin_triangles"] = skinTriangles;
    entry["interface_triangles"] = piece.tags.size() - skinTriangles;
    if (r.options.checks)
      entry["check"] = {{"closed", check.closed},     {"manifold", check.manifold},
                        {"oriented", check.oriented}, {"outward", check.outward},
                        {"euler", check.euler},       {"ball", check.isBall()},
                        {"summary", check.describe()}};
    list.push_back(std::move(entry));
  }
  report["pieces"] = std::move(list);
  const double modelVolume = std::abs(r.pair.report.modelVolume);
  report["totals"] = {
      {"pieces_volume", volume},
      {"model_volume", modelVolume},
      {"volume_error", modelVolume > 0 ? (volume - modelVolume) / modelVolume : 0.0},
      {"balls", balls},
      {"vertices", r.mapped.points.size()},
      {"skin_vertices", r.mapped.skinVertices},
      {"interface_vertices", r.mapped.interfaceVertices},
      {"mapping_fallbacks", r.mapped.fallbacks},
      {"skin_faces", skin},
      {"interface_faces", interface}};
  report["totals"]["skin"] = mapping::toString(r.mapped.skin);
  if (!r.mapped.skinFallback.empty()) report["totals"]["skin_fallback"] = r.mapped.skinFallback;
  if (!r.mapped.skinMerge.empty()) report["totals"]["skin_merge"] = r.mapped.skinMerge;
  if (r.mapped.skin == mapping::SkinMode::Exact) {
    const mapping::ExactStats& e = r.mapped.exact;
    report["totals"]["exact"] = {{"cut_triangles", e.cutTriangles},
                                 {"unsplit_polygons", e.unsplitPolygons},
                                 {"singular_crossings", e.singularCrossings},
                                 {"inverted_tets", e.invertedTets},
                                 {"unlabelled_fragments", e.unlabelled},
                                 {"dropped_fragments", e.dropped},
                                 {"steiner_points", e.steinerPoints},
                                 {"turned_elements", e.turnedElements},
                                 {"turned_after_untangling", e.turnedAfterUntangling},
                                 {"untangled_vertices", e.untangledVertices},
                                 {"stitched_loops", e.stitchedLoops},
                                 {"crossing_planes", e.failedPlanes},
                                 {"crossing_segments", e.crossingSegments},
                                 {"open_cut_pieces", e.openCutPieces},
                                 {"merged_pieces", e.mergedPieces},
                                 {"merge_rounds", e.mergeRounds}};
  }
}

void addVoxelPolycube(Json& report, const Result& r) {
  const vdbcore::VoxelPolycube& v = r.voxels;
  Json rotation = Json::array();
  for (int i = 0; i < 3; ++i)
    rotation.push_back({v.frame.rotation(i, 0), v.frame.rotation(i, 1), v.frame.rotation(i, 2)});
  report["input_kind"] = "bare mesh";
  report["voxel_polycube"] = {{"cell_size", v.frame.cellSize},
                              {"cells", ivec(v.dims)},
                              {"align", vdbcore::toString(r.options.voxel.align)},
                              {"aligned", v.aligned},
                              {"box_volume_gain", v.boxVolumeGain},
                              {"rotation", rotation},
                              {"origin", vec(v.frame.origin)},
                              {"polycube_cells", v.cellCount},
                              {"half_inside_cells", v.halfInside},
                              {"filled", v.filled},
                              {"removed", v.removed},
                              {"components", v.components},
                              {"surface_components", r.surface.components},
                              {"cut_points", r.planar.cutPoints},
                              {"corner_points", r.planar.cornerPoints},
                              {"clipped_triangles", r.planar.clippedTriangles},
                              {"joined_parts", r.planar.joinedParts},
                              {"isolated_parts", r.planar.isolatedParts}};
  if (r.repaired)
    report["repair"] = {{"voxel_size", r.repair.voxelSize},
                        {"hausdorff_estimate", r.repair.hausdorff},
                        {"triangles", r.repair.triangles}};
}

}  // namespace

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

nlohmann::ordered_json reportJson(const Result& r, bool timings) {
  const Options& o = r.options;
  Json report;
  report["parameters"] = {{"model", r.pair.modelPath},
                          {"polycube", r.pair.polycubePath},
                          {"until", toString(o.until)},
                          {"cuts", sweep::toString(o.sweep.mode)},
                          {"resolution", o.lattice.resolution},
                          {"scale", o.lattice.scale},
                          {"snap_tolerance", o.lattice.snapTolerance},
                          {"align_tolerance", o.lattice.alignTolerance}};
  if (o.until == Stage::Pieces) {
    report["parameters"]["skin"] = mapping::toString(o.mapping.skin);
    report["parameters"]["quad_size"] = o.mapping.quadSize;
    report["parameters"]["keep_open"] = !o.mapping.mergeOpenPieces;
    report["parameters"]["interfaces"] =
        o.mapping.interfaces == mapping::InterfaceMode::Planar ? "planar" : "smooth";
  }
  report["version"] = vdbcore::version();
  Json versions = {{"polyfab", vdbcore::version()}};
  for (const auto& [name, v] : vdbcore::dependencyVersions()) versions[name] = v;
  versions["embree"] = mapping::embreeVersion();
  report["versions"] = versions;
  const auto absolute = [](const std::string& p) {
    return p.empty() ? p : std::filesystem::absolute(p).string();
  };
  report["model"] = absolute(r.pair.modelPath);
  report["polycube"] = absolute(r.pair.polycubePath);
  report["pair"] = pairJson(r.pair);
  report["lattice"] = latticeJson(r);
  addEdges(report, r);
  if (r.bare) addVoxelPolycube(report, r);
  if (r.reached != Stage::Lattice) addCuboids(report, r.decomposition);
  if (r.reached == Stage::Pieces) addPieces(report, r);
  if (r.plan) report["print"] = fabrication::planJson(*r.plan, timings);
  report["warnings"] = r.warnings;
  if (timings) {
    Json t = Json::object();
    double total = 0;
    for (const auto& [name, ms] : r.timingsMs) {
      t[name] = round3(ms);
      total += ms;
    }
    t["total"] = round3(total);
    report["timings_ms"] = t;
  }
  return report;
}

}  // namespace polyfab::detail

namespace polyfab {

std::string Result::report(bool timings) const {
  return detail::reportJson(*this, timings).dump(2);
}

}  // namespace polyfab
