// Exact pieces (issue 9): closed balls whose skins are exactly the model surface.
#include <gtest/gtest.h>
#include <polyfab/examples/examples.h>
#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/mapping/checks.h>
#include <polyfab/mapping/exact.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice.h>
#include <polyfab/vdbcore/snap.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <iostream>
#include <map>
#include <random>
#include <set>

#include "reembed.h"
#include "test_common.h"

namespace {

using Eigen::Vector3d;
using polyfab::mapping::FaceTag;
using polyfab::mapping::Pieces;
namespace vdb = polyfab::vdbcore;
namespace sweep = polyfab::sweep;
namespace mapping = polyfab::mapping;

struct ExactRun {
  vdb::MeshPair pair;
  vdb::SnappedPolycube polycube;
  vdb::Lattice lattice;
  sweep::Decomposition decomposition;
  Pieces pieces;
};

// The pair snapped, rasterized and decomposed (no pieces yet).
ExactRun decomposed(vdb::MeshPair pair, sweep::CutMode mode, double scale, int resolution = 0) {
  ExactRun r;
  r.pair = std::move(pair);
  vdb::SnapOptions so;
  so.scale = scale;
  so.resolution = resolution;
  r.polycube = vdb::snapPolycube(r.pair, so);
  r.lattice = vdb::rasterize(r.polycube);
  sweep::SweepOptions sw;
  sw.mode = mode;
  r.decomposition = sweep::decompose(r.lattice, sw);
  return r;
}

ExactRun run(vdb::MeshPair pair, sweep::CutMode mode, double scale,
             mapping::InterfaceMode interfaces = mapping::InterfaceMode::Smooth,
             int resolution = 0) {
  ExactRun r = decomposed(std::move(pair), mode, scale, resolution);
  mapping::ExactOptions eo;
  eo.interfaces = interfaces;
  r.pieces = mapping::mapExact(r.pair, r.polycube, r.lattice, r.decomposition, {}, eo);
  return r;
}

// Every piece a ball; volumes sum to the model's; each model boundary triangle is covered
// exactly by its fragments and every skin vertex lies on its source triangle.
void expectExact(const ExactRun& r, bool requireBalls = true) {
  const auto checks = mapping::checkPieces(r.pieces);
  double volume = 0;
  std::size_t balls = 0;
  for (std::size_t p = 0; p < checks.size(); ++p) {
    if (requireBalls) {
      EXPECT_TRUE(checks[p].isBall()) << "piece " << p << ": " << checks[p].describe();
    }
    balls += checks[p].isBall();
    if (!requireBalls && !checks[p].isBall() && p < 6)
      std::cout << "[ exact    ] piece " << p << ": " << checks[p].describe() << "\n";
    volume += r.pieces.pieces[p].volume;
  }
  const double modelVolume = std::abs(r.pair.report.modelVolume);
  if (requireBalls) {
    EXPECT_NEAR(volume, modelVolume, 1e-9 * modelVolume);
  }
  std::cout << "[ exact    ] " << balls << "/" << checks.size() << " pieces are balls, volume "
            << volume << " of " << modelVolume << "\n";

  const auto& M = r.pair.modelPoints;
  std::vector<Vector3d> covered(r.pair.boundary.size(), Vector3d::Zero());
  const auto [lo, hi] = polyfab::io::boundingBox(M);
  const double diag = (hi - lo).norm();
  double worstOff = 0;
  for (const auto& piece : r.pieces.pieces)
    for (std::size_t f = 0; f < piece.triangles.size(); ++f) {
      if (piece.triangleTags[f] != FaceTag::Skin) continue;
      const int s = piece.triangleSources[f];
      ASSERT_GE(s, 0);
      const auto& t = piece.triangles[f];
      const auto& P = r.pieces.points;
      covered[s] += (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]) / 2;
      const auto& st = r.pair.boundary[s];
      const Vector3d n = (M[st[1]] - M[st[0]]).cross(M[st[2]] - M[st[0]]);
      if (n.norm() > 0)
        for (int v : t)
          worstOff = std::max(worstOff, std::abs(n.normalized().dot(P[v] - M[st[0]])));
    }
  EXPECT_LE(worstOff, 1e-9 * diag);
  double worstArea = 0, total = 0;
  for (std::size_t s = 0; s < r.pair.boundary.size(); ++s) {
    const auto& st = r.pair.boundary[s];
    const Vector3d area = (M[st[1]] - M[st[0]]).cross(M[st[2]] - M[st[0]]) / 2;
    worstArea = std::max(worstArea, (covered[s] - area).norm());
    total += area.norm();
  }
  EXPECT_LE(worstArea, 1e-12 * total) << "a model triangle is not covered exactly by its fragments";
}

// An example whose face-interior vertices are moved within their face (the polycube stays the
// same solid) and whose model is the warp of the moved polycube, so cut planes cross triangles.
vdb::MeshPair perturbedExample(const std::string& name, bool volume, unsigned seed) {
  auto ex = polyfab::examples::makeExample(name, {2});
  auto& pts = ex.polycubeSurface.points;
  std::vector<std::set<int>> normals(pts.size());
  for (const auto& f : ex.polycubeSurface.faces) {
    const Vector3d n = (pts[f[1]] - pts[f[0]]).cross(pts[f[2]] - pts[f[0]]);
    int axis;
    n.cwiseAbs().maxCoeff(&axis);
    for (int v : f) normals[v].insert(2 * axis + (n[axis] > 0));
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);  // < a fifth of the spacing: no fold
  for (std::size_t v = 0; v < pts.size(); ++v) {
    if (normals[v].size() != 1) continue;
    const int axis = *normals[v].begin() / 2;
    for (int a = 0; a < 3; ++a)
      if (a != axis) pts[v][a] += u(rng);
    ex.polycubeVolume.points[v] = pts[v];
  }
  for (std::size_t v = 0; v < pts.size(); ++v)
    ex.modelSurface.points[v] = polyfab::examples::exampleWarp(pts[v]);
  for (std::size_t v = 0; v < ex.polycubeVolume.points.size(); ++v)
    ex.modelVolume.points[v] = polyfab::examples::exampleWarp(ex.polycubeVolume.points[v]);
  return volume ? vdb::makePair(ex.modelVolume, ex.polycubeVolume)
                : vdb::makePair(ex.modelSurface, ex.polycubeSurface);
}

class ExactExamples : public ::testing::TestWithParam<std::tuple<std::string, bool>> {};

TEST_P(ExactExamples, PiecesAreClosedBallsAndTheSkinIsTheModel) {
  const auto& [name, volume] = GetParam();
  const auto pair = perturbedExample(name, volume, 5);
  for (auto mode : {sweep::CutMode::Paper, sweep::CutMode::Local}) {
    SCOPED_TRACE(std::string(sweep::toString(mode)));
    const ExactRun r = run(pair, mode, 1);
    EXPECT_GT(r.pieces.exact.cutTriangles, 0u);
    EXPECT_EQ(r.pieces.exact.unsplitPolygons, 0u);
    EXPECT_EQ(r.pieces.exact.singularCrossings, 0u);
    EXPECT_EQ(r.pieces.exact.unlabelled, 0u);
    EXPECT_EQ(r.pieces.exact.failedPlanes, 0u);
    expectExact(r);
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, ExactExamples,
                         ::testing::Combine(::testing::Values("u", "l", "stairs", "random:3",
                                                              "random:7"),
                                            ::testing::Bool()));

// Volume pairs and surface pairs (whose interface planes are triangulated in parallel).
TEST(Exact, SameBytesForAnyThreadCount) {
  const auto ex = polyfab::examples::makeExample("random:7", {2});
  for (const auto& pair :
       {vdb::makePair(ex.modelVolume, ex.polycubeVolume), perturbedExample("random:7", false, 5)}) {
    SCOPED_TRACE(pair.isVolume() ? "volume" : "surface");
    ExactRun many = run(pair, sweep::CutMode::Paper, 1);
    Pieces one;
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      one = mapping::mapExact(many.pair, many.polycube, many.lattice, many.decomposition);
    }
    ASSERT_EQ(one.points.size(), many.pieces.points.size());
    for (std::size_t i = 0; i < one.points.size(); ++i)
      ASSERT_EQ(one.points[i], many.pieces.points[i]);
    for (std::size_t p = 0; p < one.pieces.size(); ++p)
      EXPECT_EQ(one.pieces[p].triangles, many.pieces.pieces[p].triangles);
    if (!pair.isVolume()) {
      EXPECT_GT(many.pieces.exact.steinerPoints, 0u);
    }
  }
}

// The real pairs of ../shared/data: volume pairs must close; report the rest.
void realPair(const std::string& model, const std::string& polycube, bool requireBalls,
              mapping::ExactStats* stats = nullptr, int resolution = 0) {
  const auto m = polyfab::test::sharedData(model), p = polyfab::test::sharedData(polycube);
  if (m.empty() || p.empty()) GTEST_SKIP() << "../shared/data/" << model << " is absent; skipped";
  ExactRun r = run(vdb::loadPair(m, p), sweep::CutMode::Paper, 0, mapping::InterfaceMode::Smooth,
                   resolution);
  std::cout << "[ exact    ] inverted tets " << r.pieces.exact.invertedTets << ", unlabelled "
            << r.pieces.exact.unlabelled << ", unsplit " << r.pieces.exact.unsplitPolygons
            << ", singular " << r.pieces.exact.singularCrossings << ", failed planes "
            << r.pieces.exact.failedPlanes << "\n";
  std::size_t skin = 0, interface = 0;
  for (const auto& piece : r.pieces.pieces)
    skin += piece.skinFaces, interface += piece.interfaceFaces;
  std::cout << "[ exact    ] " << r.pair.boundary.size() << " model triangles -> " << skin
            << " skin + " << interface << " interface triangles; " << r.pieces.exact.cutTriangles
            << " cut\n";
  expectExact(r, requireBalls);
  if (stats) *stats = r.pieces.exact;
}

TEST(ExactReal, CherchiBunny) {
  realPair("cherchi2016/bunny/model_out.mesh", "cherchi2016/bunny/polycube_out.mesh", true);
}
TEST(ExactReal, CherchiHand) {
  realPair("cherchi2016/hand/model_out.mesh", "cherchi2016/hand/polycube_out.mesh", true);
}
// 26 polycube tets snapping turned over; untangled, every piece closes.
TEST(ExactReal, KittyTetClosesOnceUntangled) {
  realPair("huang2014/kitty-tet/orig.tet.vtk", "huang2014/kitty-tet/polycube.tet.vtk", true);
}
// The surface pairs whose input polycubes fold (huang2014 kitty: a strip folded over a polycube
// edge and a floor triangle poking out of a reflex corner; rockerArm: notches thinner than a
// cell): cut as they are, the pieces meeting there do not close. mapSkin() merges each with the
// pieces it meets there until every piece closes; the skin is still exactly the model's.
void expectMergedPiecesClose(const std::string& model, const std::string& polycube,
                             sweep::CutMode mode, int resolution = 0) {
  const auto m = polyfab::test::sharedData(model), c = polyfab::test::sharedData(polycube);
  if (m.empty() || c.empty()) GTEST_SKIP() << "../shared/data/" << model << " is absent; skipped";
  ExactRun r = decomposed(vdb::loadPair(m, c), mode, 0, resolution);
  mapping::MappingOptions keep;
  keep.skin = mapping::SkinMode::Exact;
  keep.mergeOpenPieces = false;
  const Pieces cut = mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, keep);
  const auto cutChecks = mapping::checkPieces(cut);
  std::vector<int> openCut;
  for (std::size_t p = 0; p < cutChecks.size(); ++p)
    if (!cutChecks[p].isBall()) openCut.push_back(int(p));
  std::vector<mapping::PieceCheck> checks;
  r.pieces = mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, {}, &checks);
  EXPECT_EQ(r.pieces.skin, mapping::SkinMode::Exact) << r.pieces.skinFallback;
  ASSERT_EQ(checks.size(), r.pieces.pieces.size());
  expectExact(r);
  EXPECT_EQ(r.pieces.exact.openCutPieces, openCut.size());
  EXPECT_EQ(r.pieces.pieces.size() + r.pieces.exact.mergedPieces, cut.pieces.size());
  std::cout << "[ exact    ] " << openCut.size() << " of " << cut.pieces.size()
            << " cut pieces open; merged into " << r.pieces.pieces.size() << " pieces in "
            << r.pieces.exact.mergeRounds << " rounds\n";
  if (openCut.empty()) {  // the exact mapping has learnt to close these cuts: nothing merged
    EXPECT_TRUE(r.pieces.skinMerge.empty());
    return;
  }
  EXPECT_GT(r.pieces.exact.mergedPieces, 0u);
  EXPECT_NE(r.pieces.skinMerge.find(std::to_string(openCut.size()) + " of "), std::string::npos)
      << r.pieces.skinMerge;
  // Whole cut pieces are merged, each group around a piece that was open; every cuboid once.
  std::map<int, int> pieceOfCuboid;
  for (std::size_t p = 0; p < r.pieces.pieces.size(); ++p)
    for (int cuboid : r.pieces.pieces[p].cuboids)
      EXPECT_TRUE(pieceOfCuboid.emplace(cuboid, int(p)).second) << "cuboid " << cuboid;
  EXPECT_EQ(pieceOfCuboid.size(), r.decomposition.cuboids.size());
  std::vector<std::vector<int>> members(r.pieces.pieces.size());
  for (std::size_t q = 0; q < cut.pieces.size(); ++q) {
    const int p = pieceOfCuboid.at(cut.pieces[q].cuboids.front());
    for (int cuboid : cut.pieces[q].cuboids) EXPECT_EQ(pieceOfCuboid.at(cuboid), p);
    members[std::size_t(p)].push_back(int(q));
  }
  for (const auto& group : members) {
    if (group.size() < 2) continue;
    EXPECT_TRUE(std::any_of(group.begin(), group.end(), [&](int q) {
      return std::binary_search(openCut.begin(), openCut.end(), q);
    })) << "pieces merged around no open cut piece";
  }
  // The skin is clipped by the same planes whatever the pieces: the same fragments.
  std::size_t skin = 0, cutSkin = 0;
  for (const auto& piece : r.pieces.pieces) skin += piece.skinFaces;
  for (const auto& piece : cut.pieces) cutSkin += piece.skinFaces;
  EXPECT_EQ(skin, cutSkin);
}

TEST(ExactMerge, KittyClosesWhereItsPolycubeFolds) {
  expectMergedPiecesClose("huang2014/kitty/orig.obj", "huang2014/kitty/polycube.obj",
                          sweep::CutMode::Paper);
}
TEST(ExactMerge, RockerArmClosesWhereItsPolycubeFolds) {
  expectMergedPiecesClose("huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj",
                          sweep::CutMode::Paper);
}
// At R = 96 the cuts also leave skin fragments with no inside cell near and neighbours across
// cut planes only (given their neighbours' piece, not dropped), and closed pieces turned inside
// out or in two shells (no defect vertex: merged with the pieces across their interfaces).
TEST(ExactMerge, RockerArmOnAFinerLattice) {
  expectMergedPiecesClose("huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj",
                          sweep::CutMode::Paper, 96);
}
// rockerArm at R = 96 with local cuts: the merged piece closes around the model's hole (a closed
// surface of genus 2), so merging cannot close every piece. Then nothing is merged: exact keeps
// the cut pieces, auto resamples them, and both say so.
TEST(ExactMerge, MergesThatDoNotCloseEveryPieceAreNotKept) {
  const auto m = polyfab::test::sharedData("huang2014/rockerArm/orig.obj"),
             c = polyfab::test::sharedData("huang2014/rockerArm/polycube.obj");
  if (m.empty() || c.empty()) GTEST_SKIP() << "../shared/data/huang2014/rockerArm is absent";
  ExactRun r = decomposed(vdb::loadPair(m, c), sweep::CutMode::Local, 0, 96);
  mapping::MappingOptions exact;
  exact.skin = mapping::SkinMode::Exact;
  std::vector<mapping::PieceCheck> checks;
  r.pieces = mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, exact, &checks);
  ASSERT_EQ(checks.size(), r.pieces.pieces.size());
  if (std::all_of(checks.begin(), checks.end(), [](const auto& k) { return k.isBall(); })) {
    EXPECT_GT(r.pieces.exact.mergedPieces, 0u);  // merging has learnt to close it
    return;
  }
  EXPECT_EQ(r.pieces.pieces.size(), r.decomposition.cuboids.size());
  EXPECT_EQ(r.pieces.exact.mergedPieces, 0u);
  EXPECT_GT(r.pieces.exact.mergeRounds, 0u);
  EXPECT_GT(r.pieces.exact.openCutPieces, 0u);
  EXPECT_NE(r.pieces.skinMerge.find("none were merged"), std::string::npos) << r.pieces.skinMerge;
  const Pieces chosen = mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, {});
  EXPECT_EQ(chosen.skin, mapping::SkinMode::Lattice);
  EXPECT_EQ(chosen.pieces.size(), r.decomposition.cuboids.size());
  EXPECT_NE(chosen.skinFallback.find("none were merged"), std::string::npos) << chosen.skinFallback;
}
TEST(ExactMerge, RockerArmMinimalCuts) {
  expectMergedPiecesClose("huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj",
                          sweep::CutMode::Minimal);
}
// A cut through a sliver that snapping collapsed onto an edge line.
TEST(ExactMerge, FandiskMinimalCuts) {
  expectMergedPiecesClose("huang2014/fandisk/orig.obj", "huang2014/fandisk/polycube.obj",
                          sweep::CutMode::Minimal);
}

// Its cut curve crossed itself on z = 32 while turned-over triangles were classified by their
// snapped normals; faced their charts' way, every plane triangulates.
TEST(ExactReal, KittySurface) {
  mapping::ExactStats stats;
  stats.failedPlanes = 1;
  realPair("huang2014/kitty/orig.obj", "huang2014/kitty/polycube.obj", false, &stats);
  if (!IsSkipped()) {
    EXPECT_EQ(stats.failedPlanes, 0u);
  }
}

}  // namespace

namespace {

TEST(ExactReal, CherchiAsmOut) {
  realPair("cherchi2016/asm/model_out.mesh", "cherchi2016/asm/polycube_out.mesh", true);
}
// At a resolution that is not a whole scale of the integer polycube, cut planes pass within
// rounding of the hex faces and of the edges to the hex centres (R = 1024: 512/13 lattice units
// per cell): the planes' order along an edge, vertices near a plane and the slab of a sliver
// are then decided exactly (bunny: 14 pieces did not close). asm_out at R = 256: snapping turns
// tets over, which untangling turns back (16 of 32 did not close).
TEST(ExactReal, CherchiBunnyAtANonIntegerScale) {
  realPair("cherchi2016/bunny/model_out.mesh", "cherchi2016/bunny/polycube_out.mesh", true, nullptr,
           1024);
}
TEST(ExactReal, CherchiAsmOutAtANonIntegerScale) {
  realPair("cherchi2016/asm/model_out.mesh", "cherchi2016/asm/polycube_out.mesh", true, nullptr,
           256);
}
// A coarse lattice: snapping turns about 500 tets over (21 of 26 pieces closed with vertex
// moves alone).
TEST(ExactReal, CherchiHandOnACoarseLattice) {
  realPair("cherchi2016/hand/model_out.mesh", "cherchi2016/hand/polycube_out.mesh", true, nullptr,
           64);
}
TEST(ExactReal, CherchiAsmIn) {
  realPair("cherchi2016/asm/model_in.mesh", "cherchi2016/asm/polycube_in.mesh", true);
}
// Folded along polycube edges and with a triangle snapped flat onto one (its three vertices on
// one edge line, across a corner): the chains are re-spaced, the charts re-embedded, the flat
// triangle's fragments go to the pieces around them and the seam it leaves is stitched.
TEST(ExactReal, FandiskSurface) {
  mapping::ExactStats stats;
  realPair("huang2014/fandisk/orig.obj", "huang2014/fandisk/polycube.obj", true, &stats);
  EXPECT_EQ(stats.dropped, 0u);
}
TEST(ExactReal, RockerArmSurface) {
  realPair("huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj", false);
}

}  // namespace

namespace {

TEST(Exact, SkinModesByName) {
  EXPECT_EQ(mapping::skinModeFromString("exact"), mapping::SkinMode::Exact);
  EXPECT_EQ(mapping::skinModeFromString("lattice"), mapping::SkinMode::Lattice);
  EXPECT_STREQ(mapping::toString(mapping::SkinMode::Lattice), "lattice");
  EXPECT_THROW(mapping::skinModeFromString("quads"), polyfab::InputError);
  EXPECT_EQ(mapping::MappingOptions().skin, mapping::SkinMode::Auto);
}

// Surface interfaces: quadSize scales the spacing near the skin (in cut-curve segments), so a
// larger one gives fewer interface points; the pieces close either way.
TEST(Exact, QuadSizeCoarsensSurfaceInterfaces) {
  const ExactRun r = run(perturbedExample("random:7", false, 5), sweep::CutMode::Paper, 1);
  mapping::ExactOptions coarse;
  coarse.quadSize = 4;
  ExactRun c = r;
  c.pieces = mapping::mapExact(c.pair, c.polycube, c.lattice, c.decomposition, {}, coarse);
  EXPECT_GT(r.pieces.exact.steinerPoints, 0u);
  EXPECT_LT(c.pieces.exact.steinerPoints, r.pieces.exact.steinerPoints);
  std::size_t fine = 0, few = 0;
  for (const auto& p : r.pieces.pieces) fine += p.interfaceFaces;
  for (const auto& p : c.pieces.pieces) few += p.interfaceFaces;
  EXPECT_LT(few, fine);
  expectExact(c);
}

TEST(Exact, MapSkinDispatches) {
  const ExactRun r = run(perturbedExample("l", true, 1), sweep::CutMode::Paper, 1);
  mapping::MappingOptions o;
  const Pieces exact = mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, o);
  o.skin = mapping::SkinMode::Lattice;
  const Pieces lattice = mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, o);
  ASSERT_FALSE(exact.pieces.empty());
  EXPECT_TRUE(exact.pieces[0].quads.empty());
  EXPECT_FALSE(exact.pieces[0].triangles.empty());
  EXPECT_FALSE(lattice.pieces[0].quads.empty());
  EXPECT_TRUE(lattice.pieces[0].triangles.empty());
}

}  // namespace

namespace {

// Skin auto keeps exact pieces where they all close, and falls back to the lattice resampling,
// saying why, where they do not (huang2014 kitty at R = 64 with its open cut pieces not merged).
TEST(ExactAuto, KeepsExactPiecesThatClose) {
  const ExactRun r = run(perturbedExample("l", true, 1), sweep::CutMode::Paper, 1);
  std::vector<mapping::PieceCheck> checks{mapping::PieceCheck()};
  const Pieces p =
      mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, {}, &checks);
  EXPECT_EQ(p.skin, mapping::SkinMode::Exact);
  EXPECT_TRUE(p.skinFallback.empty()) << p.skinFallback;
  // The checks auto made are handed back (the facade does not check again), and are the checks.
  const auto again = mapping::checkPieces(p);
  ASSERT_EQ(checks.size(), again.size());
  for (std::size_t i = 0; i < checks.size(); ++i) {
    EXPECT_TRUE(checks[i].isBall());
    EXPECT_EQ(checks[i].describe(), again[i].describe());
    EXPECT_EQ(checks[i].faces, again[i].faces);
  }
  mapping::MappingOptions lattice;
  lattice.skin = mapping::SkinMode::Lattice;
  mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, lattice, &checks);
  EXPECT_TRUE(checks.empty());
}

TEST(ExactAuto, FallsBackToTheLatticeWhenExactPiecesDoNotClose) {
  POLYFAB_SHARED_OR_SKIP(m, "huang2014/kitty/orig.obj");
  POLYFAB_SHARED_OR_SKIP(c, "huang2014/kitty/polycube.obj");
  vdb::MeshPair pair = vdb::loadPair(m, c);
  vdb::SnapOptions so;
  so.resolution = 64;
  const vdb::SnappedPolycube polycube = vdb::snapPolycube(pair, so);
  const vdb::Lattice lattice = vdb::rasterize(polycube);
  const sweep::Decomposition d = sweep::decompose(lattice, {});
  // Without merging the pieces that do not close (ExactMerge above).
  mapping::MappingOptions exactOnly;
  exactOnly.skin = mapping::SkinMode::Exact;
  exactOnly.mergeOpenPieces = false;
  const Pieces exact = mapping::mapSkin(pair, polycube, lattice, d, {}, exactOnly);
  std::size_t exactBalls = 0;
  for (const auto& check : mapping::checkPieces(exact)) exactBalls += check.isBall();
  mapping::MappingOptions autoOnly;
  autoOnly.mergeOpenPieces = false;
  const Pieces chosen = mapping::mapSkin(pair, polycube, lattice, d, {}, autoOnly);
  if (exactBalls == exact.pieces.size()) {
    // The exact mapping has learnt to close kitty: auto must then keep it.
    EXPECT_EQ(chosen.skin, mapping::SkinMode::Exact);
    return;
  }
  EXPECT_EQ(chosen.skin, mapping::SkinMode::Lattice);
  EXPECT_NE(chosen.skinFallback.find("not closed balls"), std::string::npos) << chosen.skinFallback;
  for (const auto& check : mapping::checkPieces(chosen)) EXPECT_TRUE(check.isBall());
}

}  // namespace

namespace {

// Snapping turns polycube elements over (tests/data/repair: a folded and an inverted tet
// pair); the exact mapping moves the vertices back within their planes and every piece closes.
TEST(ExactUntangle, RepairPairsClose) {
  for (const std::string name : {"folded", "inverted"}) {
    SCOPED_TRACE(name);
    vdb::MeshPair pair = vdb::loadPair(polyfab::test::testData("repair/" + name + "_model.vtk"),
                                       polyfab::test::testData("repair/" + name + "_polycube.vtk"));
    const ExactRun r = run(std::move(pair), sweep::CutMode::Paper, 0);
    EXPECT_GT(r.pieces.exact.turnedElements, 0u);
    EXPECT_EQ(r.pieces.exact.turnedAfterUntangling, 0u);
    EXPECT_GT(r.pieces.exact.untangledVertices, 0u);
    EXPECT_EQ(r.pieces.exact.invertedTets, 0u);
    expectExact(r);
  }
}

// Decompose and map a polycube folded by hand: snapping's turned elements are all turned back
// and the pieces are exact.
void mapFoldedAndExpectExact(ExactRun& r) {
  r.lattice = vdb::rasterize(r.polycube);
  r.decomposition = sweep::decompose(r.lattice, {});
  r.pieces = mapping::mapExact(r.pair, r.polycube, r.lattice, r.decomposition);
  EXPECT_GT(r.pieces.exact.turnedElements, 0u);
  EXPECT_EQ(r.pieces.exact.turnedAfterUntangling, 0u);
  expectExact(r);
}

// A surface pair whose snapped polycube has a face vertex pushed across its neighbours within
// its plane, as snapping does near polycube edges of real data (the pair's own polycube, and so
// its charts, stay clean). Untangled, the pieces close and the skin is still exactly the model.
TEST(ExactUntangle, FoldedSurfaceTriangleIsTurnedBack) {
  ExactRun r;
  r.pair = perturbedExample("l", false, 5);
  r.polycube = vdb::snapPolycube(r.pair, [] {
    vdb::SnapOptions so;
    so.scale = 1;
    return so;
  }());
  auto& P = r.polycube.points;
  std::vector<std::set<int>> planes(P.size()), ring(P.size());
  for (std::size_t t = 0; t < r.polycube.triangles.size(); ++t) {
    const auto& f = r.polycube.triangles[t];
    for (int k = 0; k < 3; ++k) {
      planes[f[k]].insert(r.polycube.trianglePlane[t]);
      ring[f[k]].insert(f[(k + 1) % 3]);
    }
  }
  // The first vertex inside a face, moved in its plane past its farthest neighbour.
  int moved = -1;
  for (std::size_t v = 0; v < P.size() && moved < 0; ++v)
    if (planes[v].size() == 1 && ring[v].size() >= 4) moved = int(v);
  ASSERT_GE(moved, 0);
  const int axis = vdb::facePlaneAxis(*planes[moved].begin());
  int far = *ring[moved].begin();
  for (int u : ring[moved])
    if ((P[u] - P[moved]).norm() > (P[far] - P[moved]).norm()) far = u;
  Vector3d target = P[moved] + 1.5 * (P[far] - P[moved]);
  target[axis] = P[moved][axis];
  P[moved] = target;
  mapFoldedAndExpectExact(r);
}

}  // namespace

namespace {

// A snapped surface polycube and, per vertex, the planes it lies on and its neighbours.
struct Folded {
  ExactRun r;
  std::vector<std::set<int>> planes, ring;
  explicit Folded(unsigned seed) {
    r.pair = perturbedExample("l", false, seed);
    vdb::SnapOptions so;
    so.scale = 1;
    r.polycube = vdb::snapPolycube(r.pair, so);
    const auto& P = r.polycube.points;
    planes.resize(P.size());
    ring.resize(P.size());
    for (std::size_t t = 0; t < r.polycube.triangles.size(); ++t) {
      const auto& f = r.polycube.triangles[t];
      for (int k = 0; k < 3; ++k) {
        planes[f[k]].insert(r.polycube.trianglePlane[t]);
        ring[f[k]].insert(f[(k + 1) % 3]);
        ring[f[(k + 1) % 3]].insert(f[k]);
      }
    }
  }
  std::size_t turned(const std::vector<Vector3d>& P) const {
    std::size_t n = 0;
    const auto& O = r.pair.polycubePoints;
    for (std::size_t t = 0; t < r.polycube.triangles.size(); ++t) {
      const auto& f = r.polycube.triangles[t];
      const int a = vdb::facePlaneAxis(r.polycube.trianglePlane[t]);
      const double want = (O[f[1]] - O[f[0]]).cross(O[f[2]] - O[f[0]])[a];
      const double now = (P[f[1]] - P[f[0]]).cross(P[f[2]] - P[f[0]])[a];
      n += !(want * now > 0);
    }
    return n;
  }
  // Re-embedded, only coordinates off a vertex's planes may change.
  void expectOnPlanes(const std::vector<Vector3d>& before, const std::vector<Vector3d>& after) {
    for (std::size_t v = 0; v < before.size(); ++v)
      for (int code : planes[v]) {
        const int a = vdb::facePlaneAxis(code);
        EXPECT_EQ(before[v][a], after[v][a]) << "vertex " << v << " left its plane";
      }
  }
  void mapAndExpectExact() { mapFoldedAndExpectExact(r); }
  // The first vertex inside a face with at least 5 neighbours, and the move within its plane
  // that throws it three times past its farthest neighbour (a whole fan turns over).
  std::pair<int, Vector3d> faceVertexThrow() const {
    const auto& P = r.polycube.points;
    int moved = -1;
    for (std::size_t v = 0; v < P.size() && moved < 0; ++v)
      if (planes[v].size() == 1 && ring[v].size() >= 5) moved = int(v);
    if (moved < 0) return {-1, Vector3d::Zero()};
    const int axis = vdb::facePlaneAxis(*planes[moved].begin());
    int far = *ring[moved].begin();
    for (int u : ring[moved])
      if ((P[u] - P[moved]).norm() > (P[far] - P[moved]).norm()) far = u;
    Vector3d shift = 3.0 * (P[far] - P[moved]);
    shift[axis] = 0;
    return {moved, shift};
  }
};

// A whole fan turned over: a face vertex thrown three times past its farthest neighbour. The
// chart's Tutte patch puts it back inside its ring; nothing leaves its plane.
TEST(ExactReembed, FoldedChartFanIsReembedded) {
  Folded f(5);
  auto& P = f.r.polycube.points;
  const auto [moved, shift] = f.faceVertexThrow();
  ASSERT_GE(moved, 0);
  P[moved] += shift;
  ASSERT_GT(f.turned(P), 1u);
  std::vector<Vector3d> points = P;
  const auto stats = mapping::detail::reembedFolds(f.r.pair, f.r.polycube, points);
  EXPECT_EQ(f.turned(points), 0u);
  EXPECT_GE(stats.patches, 1u);
  f.expectOnPlanes(P, points);
  f.mapAndExpectExact();
}

// The pair's own polycube folded within a face (huang2014's kitty is, next to a reflex corner):
// the same throw made in the input. Snapping gives the folded triangles their face's side (the
// sign of its signed area), not their own, so the mapping sees them turned and re-embeds them,
// and the pieces close.
TEST(ExactReembed, FoldedInputChartFacesItsSheetsWay) {
  Folded f(5);
  ASSERT_EQ(f.r.polycube.foldedTriangles, 0u);
  const std::vector<int> sides = f.r.polycube.triangleSide;
  const auto [moved, shift] = f.faceVertexThrow();
  ASSERT_GE(moved, 0);
  f.r.pair.polycubePoints[moved] += shift / f.r.polycube.scale;
  f.r.polycube = vdb::snapPolycube(f.r.pair, [] {
    vdb::SnapOptions so;
    so.scale = 1;
    return so;
  }());
  EXPECT_GT(f.r.polycube.foldedTriangles, 1u);
  EXPECT_EQ(f.r.polycube.triangleSide, sides);  // every triangle faces its face's way
  ASSERT_FALSE(f.r.polycube.warnings.empty());
  EXPECT_NE(f.r.polycube.warnings.back().find("folded"), std::string::npos);
  f.mapAndExpectExact();
}

// A vertex of a polycube edge pushed along its line past the next one: the chain runs back and
// forth, turning triangles of both charts over. Re-spaced, it runs corner to corner again.
TEST(ExactReembed, OutOfOrderEdgeChainIsRespaced) {
  Folded f(7);
  auto& P = f.r.polycube.points;
  auto freeAxis = [&](int v) {
    std::array<bool, 3> fixed{{false, false, false}};
    for (int code : f.planes[v]) fixed[vdb::facePlaneAxis(code)] = true;
    return fixed[0] + fixed[1] + fixed[2] == 2
               ? int(std::find(fixed.begin(), fixed.end(), false) - fixed.begin())
               : -1;
  };
  int moved = -1, next = -1, axis = -1;
  for (std::size_t v = 0; v < P.size() && moved < 0; ++v) {
    axis = freeAxis(int(v));
    if (axis < 0) continue;
    for (int u : f.ring[v])
      if (freeAxis(u) == axis && f.planes[u] == f.planes[v]) {
        // u beyond v on the line, with another chain vertex past u to keep the corner fixed
        bool inner = false;
        for (int w : f.ring[u])
          inner |= w != int(v) && f.planes[w] == f.planes[u] && freeAxis(w) == axis;
        if (inner) {
          moved = int(v), next = u;
          break;
        }
      }
  }
  ASSERT_GE(moved, 0);
  P[moved][axis] = P[next][axis] + 0.5 * (P[next][axis] - P[moved][axis]);
  ASSERT_GT(f.turned(P), 0u);
  std::vector<Vector3d> points = P;
  const auto stats = mapping::detail::reembedFolds(f.r.pair, f.r.polycube, points);
  EXPECT_GE(stats.chains, 1u);
  EXPECT_EQ(f.turned(points), 0u);
  f.expectOnPlanes(P, points);
  f.mapAndExpectExact();
}

}  // namespace
