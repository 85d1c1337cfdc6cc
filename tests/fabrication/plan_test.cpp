// The print plan end to end: examples and the shared pairs, scaled to 300 mm, on a 180 mm cube
// printer; its 3MF read back with lib3mf and, when installed, listed by PrusaSlicer.
#include <polyfab/examples/examples.h>
#include <polyfab/fabrication/interlock.h>
#include <polyfab/fabrication/plan.h>
#include <polyfab/fabrication/threemf.h>
#include <polyfab/io/error.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/output/output.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice.h>
#include <polyfab/vdbcore/pair.h>
#include <polyfab/vdbcore/snap.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <type_traits>

#include "test_common.h"

namespace polyfab::test {
namespace {

namespace fab = polyfab::fabrication;
namespace vdb = polyfab::vdbcore;

struct Mapped {
  mapping::Pieces pieces;
  sweep::Decomposition decomposition;
  std::size_t minimalCount = 0;
  double mappingMs = 0;  ///< mapPieces alone
};

Mapped mapPair(const vdb::MeshPair& pair, const vdb::SnapOptions& so, sweep::CutMode mode) {
  const vdb::SnappedPolycube polycube = vdb::snapPolycube(pair, so);
  const vdb::Lattice lattice = vdb::rasterize(polycube);
  Mapped m;
  sweep::SweepOptions minimal;
  minimal.mode = sweep::CutMode::Minimal;
  m.minimalCount = sweep::decompose(lattice, minimal).cuboids.size();
  sweep::SweepOptions options;
  options.mode = mode;
  m.decomposition = sweep::decompose(lattice, options);
  const auto start = std::chrono::steady_clock::now();
  m.pieces = mapping::mapPieces(pair, polycube, lattice, m.decomposition);
  m.mappingMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return m;
}

// A synthetic example (surface pair) at a lattice scale (0: automatic), cut in paper mode.
Mapped exampleMapped(const std::string& name, int refine = 2, double scale = 4) {
  const auto ex = polyfab::examples::makeExample(name, {refine});
  const auto pair = vdb::makePair(ex.modelSurface, ex.polycubeSurface);
  vdb::SnapOptions so;
  so.scale = scale;
  return mapPair(pair, so, sweep::CutMode::Paper);
}

fab::PlanOptions options300() {
  fab::PlanOptions o;
  o.printer = fab::parsePrinter("180x180x180");
  o.scale.modelSize = 300;
  return o;
}

// Every promise of the plan that does not depend on the shape.
void expectSound(const fab::Plan& plan, const Mapped& m, const std::string& label) {
  const Eigen::Vector3d size = plan.printer.size;
  const double c = plan.clearance, tol = 1e-6 * size.maxCoeff();
  double before = 0, after = 0;
  for (const auto& p : m.pieces.pieces) before += std::abs(p.volume);
  before *= std::pow(plan.millimetresPerUnit, 3);
  std::vector<int> used(m.pieces.pieces.size(), 0);
  for (const auto& p : plan.pieces) {
    after += p.volume;
    for (int s : p.sources) ++used[s];
    if (!p.fits) continue;
    for (const auto& q : plan.posedPoints(p.id)) {
      ASSERT_GE(q.x(), c - tol) << label << " piece " << p.id;
      ASSERT_GE(q.y(), c - tol) << label << " piece " << p.id;
      ASSERT_GE(q.z(), -tol) << label << " piece " << p.id;
      ASSERT_LE(q.x(), size.x() - c + tol) << label << " piece " << p.id;
      ASSERT_LE(q.y(), size.y() - c + tol) << label << " piece " << p.id;
      ASSERT_LE(q.z(), size.z() - c + tol) << label << " piece " << p.id;
    }
  }
  for (int u : used) EXPECT_EQ(u, 1) << label;
  // Free merges are never interlocked: each merged piece comes out of the rest along some axis.
  const fab::Removability removability(m.decomposition);
  for (const auto& p : plan.pieces)
    if (plan.merge == fab::MergeMode::Free && p.sources.size() > 1) {
      EXPECT_NE(p.freeDirections, 0) << label << " piece " << p.id;
      EXPECT_EQ(p.freeDirections, removability.freeDirections(p.cuboids)) << label;
    }
  // No piece is thinner than the minimum thickness unless the plan reports it.
  for (const auto& p : plan.pieces) {
    if (!std::count(plan.slivers.begin(), plan.slivers.end(), p.id)) {
      EXPECT_GE(p.thickness, 3.0) << label << " piece " << p.id;
    }
  }
  // Merged meshes stay closed: their volumes add up to the input pieces' volume.
  EXPECT_NEAR(after, before, 1e-6 * before) << label;
  // A piece that fits no orientation is an input piece too large by itself, never a merge.
  for (int u : plan.unfitting) {
    EXPECT_EQ(plan.pieces[u].sources.size(), 1u) << label << " piece " << u;
    std::cout << label << ": input piece " << plan.pieces[u].sources[0]
              << " fits no orientation, box " << plan.pieces[u].box.size().transpose() << " mm\n";
  }
  // Assembly: every piece after the first touches an earlier one.
  ASSERT_EQ(plan.assembly.size(), plan.pieces.size());
  for (std::size_t k = 1; k < plan.assembly.size(); ++k)
    EXPECT_FALSE(plan.assembly[k].touches.empty()) << label << " step " << k;
  const auto json = fab::planJson(plan);
  EXPECT_EQ(json["pieces_after"], plan.pieces.size());
  EXPECT_EQ(json["pieces"].size(), plan.pieces.size());
}

void report(const fab::Plan& plan, const Mapped& m, const std::string& label) {
  double support = 0;
  for (const auto& p : plan.pieces) support += p.orientation.support.volume;
  std::cout << label << ": pieces " << plan.piecesBefore << " -> " << plan.pieces.size()
            << " (minimal cut " << m.minimalCount << ", lower bound " << plan.lowerBound
            << (plan.exact ? ", proven" : "") << "), plates " << plan.plates << ", slivers "
            << plan.slivers.size() << ", support " << support / 1000 << " cm3, plan "
            << plan.milliseconds << " ms (mapping " << m.mappingMs << " ms)\n";
}

void expectCounts(const fab::Plan& plan, const Mapped& m, const std::string& label) {
  const std::size_t n = plan.pieces.size();
  const std::size_t lb = std::size_t(plan.lowerBound);
  EXPECT_LE(n, std::max(m.minimalCount / 2, lb + 1)) << label;
  EXPECT_LE(n, 3 * lb + 1) << label;
}

TEST(Plan, ExamplesFitTheSmallPrinter) {
  for (const std::string name : {"u", "l", "stairs", "random:7"}) {
    const Mapped m = exampleMapped(name);
    const fab::Plan plan = fab::makePlan(m.pieces, m.decomposition, options300());
    report(plan, m, name);
    expectSound(plan, m, name);
    expectCounts(plan, m, name);
  }
}

// A free merge over coarse nodes (the pieces agglomerated first into parts that fit a sixth of
// the printer: here a large one) keeps every promise and finds as few pieces as the search over
// the pieces themselves.
TEST(Plan, CoarseNodesKeepThePlanSound) {
  for (const std::string name : {"random:7", "stairs", "u"}) {
    const Mapped m = exampleMapped(name);
    fab::PlanOptions o = options300();
    o.printer = fab::parsePrinter("700x700x700");
    o.scale.modelSize = 150;
    const fab::Plan fine = fab::makePlan(m.pieces, m.decomposition, o);
    o.coarsenAbove = 3;
    const fab::Plan coarse = fab::makePlan(m.pieces, m.decomposition, o);
    report(coarse, m, name + " coarse");
    EXPECT_EQ(fine.searchNodes, m.pieces.pieces.size()) << name;
    EXPECT_LT(coarse.searchNodes, fine.searchNodes) << name;
    expectSound(coarse, m, name + " coarse");
    EXPECT_EQ(coarse.pieces.size(), fine.pieces.size()) << name;
  }
}

TEST(Plan, MergeModesOrderTheCounts) {
  const Mapped m = exampleMapped("random:7");
  fab::PlanOptions o = options300();
  std::size_t count[3];
  for (const auto mode : {fab::MergeMode::None, fab::MergeMode::Box, fab::MergeMode::Free}) {
    o.merge = mode;
    const fab::Plan plan = fab::makePlan(m.pieces, m.decomposition, o);
    expectSound(plan, m, fab::toString(mode));
    count[int(mode)] = plan.pieces.size();
  }
  EXPECT_GE(count[0], count[1]);
  EXPECT_GE(count[1], count[2]);
  EXPECT_THROW(fab::mergeModeFromString("loose"), InputError);
}

TEST(Plan, SliversAreMergedOrReported) {
  // The "l" example at a tiny model size: every piece is thinner than 3 mm; all fit together.
  const Mapped m = exampleMapped("l", 1, 0);
  ASSERT_GT(m.pieces.pieces.size(), 1u);
  fab::PlanOptions o = options300();
  o.scale.modelSize = 4;
  o.merge = fab::MergeMode::None;
  const fab::Plan plan = fab::makePlan(m.pieces, m.decomposition, o);
  EXPECT_EQ(plan.pieces.size(), 1u);
  EXPECT_EQ(plan.slivers.size(), 1u);  // the whole model is still thinner than 3 mm
}

TEST(Plan, ThreeMfRoundTripAndPrusaSlicer) {
  const Mapped m = exampleMapped("u");
  const fab::Plan plan = fab::makePlan(m.pieces, m.decomposition, options300());
  TempDir dir;
  const std::string path = (dir / "pieces.3mf").string();
  fab::writePlan3mf(plan, path);
  const auto objects = fab::read3mf(path);
  ASSERT_EQ(objects.size(), plan.pieces.size());
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto& p = plan.pieces[k];
    char name[32];
    std::snprintf(name, sizeof name, "piece_%03d", p.id);
    EXPECT_EQ(objects[k].name, name);
    ASSERT_EQ(objects[k].triangles.size(), p.mesh.triangles.size()) << name;
    EXPECT_EQ(objects[k].triangles, p.mesh.triangles) << name;
    const auto posed = plan.posedPoints(p.id);
    ASSERT_EQ(objects[k].points.size(), posed.size()) << name;
    for (std::size_t i = 0; i < posed.size(); ++i)
      // Stored as float, written by lib3mf 1.8 with 6 decimals: intact to a micrometre plus
      // a few float steps (under 0.1 um at 300 mm).
      for (int a = 0; a < 3; ++a)
        EXPECT_LE(std::abs(objects[k].points[i][a] - posed[i][a]),
                  1e-6 + std::ldexp(std::abs(posed[i][a]), -21))
            << name << " " << i;
    EXPECT_EQ(objects[k].translation, fab::plateOffset(plan, p.plate).cast<float>().cast<double>());
  }
  EXPECT_THROW(fab::read3mf((dir / "absent.3mf").string()), IoError);

  if (std::system("command -v prusa-slicer > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "prusa-slicer is not installed (apt-get install -y prusa-slicer); skipped";
  // Its own data folder: PrusaSlicer keeps a config folder that concurrent runs contend for.
  const std::string command =
      "prusa-slicer --datadir '" + path + ".datadir' --info '" + path + "' 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe);
  std::string out;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), int(buffer.size()), pipe.get())) out += buffer.data();
  // --info prints one block per object (without its name): one per piece, each a closed mesh
  // of the piece's triangle count, in the order of the build items.
  std::size_t blocks = 0, at = 0;
  while ((at = out.find("[pieces.3mf]", at)) != std::string::npos) ++blocks, ++at;
  EXPECT_EQ(blocks, plan.pieces.size()) << out;
  for (const auto& p : plan.pieces)
    EXPECT_NE(out.find("number_of_facets = " + std::to_string(p.mesh.triangles.size())),
              std::string::npos)
        << p.id;
  EXPECT_EQ(out.find("manifold = no"), std::string::npos) << out;
}

// ThreeMfObject is not an aggregate: {name, points, triangles, {}} (which left the Eigen
// translation uninitialised) no longer compiles, and the constructors zero it.
static_assert(!std::is_aggregate_v<fab::ThreeMfObject>);
static_assert(
    !std::is_constructible_v<fab::ThreeMfObject, std::string, std::vector<Eigen::Vector3d>,
                             std::vector<std::array<int, 3>>, Eigen::Vector3d>);

TEST(Plan, ThreeMfObjectStartsAtTheOrigin) {
  EXPECT_EQ(fab::ThreeMfObject().translation, Eigen::Vector3d::Zero());
  const fab::ThreeMfObject o("p", {Eigen::Vector3d(1, 2, 3)}, {});
  EXPECT_EQ(o.translation, Eigen::Vector3d::Zero());
  EXPECT_EQ(fab::ThreeMfObject(o).at(Eigen::Vector3d(4, 5, 6)).translation,
            Eigen::Vector3d(4, 5, 6));
}

// One plate a file: its pieces in print pose at their bed places, which PrusaSlicer slices on a
// bed of the printer's size without moving them (every extrusion inside the bed).
TEST(Plan, PlateFileSlicesOnThePrinterBed) {
  const Mapped m = exampleMapped("u");
  const fab::Plan plan = fab::makePlan(m.pieces, m.decomposition, options300());
  ASSERT_GE(plan.plates, 1);
  TempDir dir;
  const std::string path = (dir / "plate_01.3mf").string();
  fab::writePlate3mf(plan, 0, path);
  EXPECT_THROW(fab::writePlate3mf(plan, plan.plates, path + ".x"), InputError);
  const auto objects = fab::read3mf(path);
  std::size_t onPlate = 0;
  for (const auto& p : plan.pieces) {
    if (p.plate != 0) continue;
    ASSERT_LT(onPlate, objects.size());
    const auto& o = objects[onPlate++];
    EXPECT_EQ(o.name, polyfab::output::pieceName(p.id));
    EXPECT_EQ(o.translation, Eigen::Vector3d::Zero());
    const auto posed = plan.posedPoints(p.id);
    ASSERT_EQ(o.points.size(), posed.size());
    for (std::size_t i = 0; i < posed.size(); ++i)
      EXPECT_LE((o.points[i] - posed[i]).lpNorm<Eigen::Infinity>(), 1e-4);
  }
  EXPECT_EQ(onPlate, objects.size());

  if (std::system("command -v prusa-slicer > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "prusa-slicer is not installed (apt-get install -y prusa-slicer); skipped";
  const Eigen::Vector3d bed = plan.printer.size;
  char shape[160];
  std::snprintf(shape, sizeof shape, "0x0,%gx0,%gx%g,0x%g --max-print-height %g", bed.x(), bed.x(),
                bed.y(), bed.y(), bed.z());
  const std::string gcode = (dir / "plate_01.gcode").string();
  const std::string command = "prusa-slicer --datadir '" + gcode + ".datadir' --export-gcode " +
                              "--dont-arrange --bed-shape " + shape + " --output '" + gcode +
                              "' '" + path + "' > '" + gcode + ".log' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command << "\n" << readText(gcode + ".log");
  std::istringstream text(readText(gcode));
  std::string line;
  std::size_t moves = 0;
  while (std::getline(text, line)) {
    if (line.rfind("G1 ", 0) != 0) continue;
    std::istringstream words(line.substr(3));
    std::string w;
    while (words >> w && w[0] != ';')
      if (w[0] == 'X' || w[0] == 'Y') {
        const double v = std::stod(w.substr(1));
        EXPECT_GE(v, 0) << line;
        EXPECT_LE(v, w[0] == 'X' ? bed.x() : bed.y()) << line;
        ++moves;
      }
  }
  EXPECT_GT(moves, 1000u);
}

TEST(Plan, BadOptionsAreInputErrors) {
  const Mapped m = exampleMapped("u", 1, 0);
  fab::PlanOptions o = options300();
  o.minThickness = -1;
  EXPECT_THROW(fab::makePlan(m.pieces, m.decomposition, o), InputError);
  o = options300();
  o.support.overhangDegrees = 95;
  EXPECT_THROW(fab::makePlan(m.pieces, m.decomposition, o), InputError);
  o = options300();
  o.clearance = 100;
  EXPECT_THROW(fab::makePlan(m.pieces, m.decomposition, o), InputError);
}

// The shared third-party pairs (skipped where ../shared/data is absent).
void sharedPair(const std::string& model, const std::string& polycube, sweep::CutMode mode) {
  const auto mp = sharedData(model), pp = sharedData(polycube);
  if (mp.empty() || pp.empty()) GTEST_SKIP() << "../shared/data/" << model << " is absent; skipped";
  const vdb::MeshPair pair = vdb::loadPair(mp, pp);
  const Mapped m = mapPair(pair, {}, mode);
  const fab::Plan plan = fab::makePlan(m.pieces, m.decomposition, options300());
  const std::string label = model + " (" + sweep::toString(mode) + ")";
  report(plan, m, label);
  expectSound(plan, m, label);
  expectCounts(plan, m, label);
}

struct SharedCase {
  const char* name;
  const char* model;
  const char* polycube;
  sweep::CutMode mode;
};

class PlanSharedData : public ::testing::TestWithParam<SharedCase> {};

TEST_P(PlanSharedData, FitsCountsAndReport) {
  sharedPair(GetParam().model, GetParam().polycube, GetParam().mode);
}

INSTANTIATE_TEST_SUITE_P(
    Pairs, PlanSharedData,
    ::testing::Values(SharedCase{"BunnyPaper", "cherchi2016/bunny/model_out.mesh",
                                 "cherchi2016/bunny/polycube_out.mesh", sweep::CutMode::Paper},
                      SharedCase{"BunnyMinimal", "cherchi2016/bunny/model_out.mesh",
                                 "cherchi2016/bunny/polycube_out.mesh", sweep::CutMode::Minimal},
                      SharedCase{"HandPaper", "cherchi2016/hand/model_out.mesh",
                                 "cherchi2016/hand/polycube_out.mesh", sweep::CutMode::Paper},
                      SharedCase{"AsmOutPaper", "cherchi2016/asm/model_out.mesh",
                                 "cherchi2016/asm/polycube_out.mesh", sweep::CutMode::Paper},
                      SharedCase{"KittyTetPaper", "huang2014/kitty-tet/orig.tet.vtk",
                                 "huang2014/kitty-tet/polycube.tet.vtk", sweep::CutMode::Paper}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace polyfab::test

namespace polyfab::test {
namespace {

// Total filament (mm) PrusaSlicer uses for one 3MF with supports on, or -1 when it fails.
double slicedFilament(const std::string& path, const std::string& gcode) {
  const std::string command =
      "prusa-slicer --datadir '" + gcode +
      ".datadir' --export-gcode --support-material "
      "--support-material-auto "
      "--bed-shape 0x0,1000x0,1000x1000,0x1000 --max-print-height 1000 --dont-arrange "
      "--output '" +
      gcode + "' '" + path + "' > '" + gcode + ".log' 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::cerr << "prusa-slicer failed: " << command << "\n" << readText(gcode + ".log") << "\n";
    return -1;
  }
  const std::string text = readText(gcode);
  const std::string key = "; filament used [mm] = ";
  const std::size_t at = text.find(key);
  return at == std::string::npos ? -1 : std::stod(text.substr(at + key.size()));
}

TEST(PlanSlicer, OrientedPiecesUseNoMoreSupportThanAssembled) {
  if (std::system("command -v prusa-slicer > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "prusa-slicer is not installed (apt-get install -y prusa-slicer); skipped";
  const Mapped m = exampleMapped("u");
  const fab::Plan plan = fab::makePlan(m.pieces, m.decomposition, options300());
  TempDir dir;
  double oriented = 0, assembled = 0;
  for (const auto& p : plan.pieces) {
    // Each piece alone, in its print pose and in its assembled orientation (moved onto the bed).
    fab::ThreeMfObject o{"piece", plan.posedPoints(p.id), p.mesh.triangles};
    fab::ThreeMfObject a{"piece", p.mesh.points, p.mesh.triangles};
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
    for (const auto& q : a.points) lo = lo.cwiseMin(q);
    for (auto& q : a.points) q += Eigen::Vector3d(10, 10, 0) - lo;
    const Eigen::Vector2d shift = Eigen::Vector2d(10, 10) -
                                  p.orientation.pose.translation.head<2>() +
                                  Eigen::Vector2d::Constant(plan.clearance);
    for (auto& q : o.points) q.head<2>() += shift;
    const std::string po = (dir / "o.3mf").string(), pa = (dir / "a.3mf").string();
    fab::write3mf(po, {o});
    fab::write3mf(pa, {a});
    const double fo = slicedFilament(po, (dir / "o.gcode").string());
    const double fa = slicedFilament(pa, (dir / "a.gcode").string());
    ASSERT_GT(fo, 0) << "prusa-slicer failed on piece " << p.id;
    ASSERT_GT(fa, 0) << "prusa-slicer failed on piece " << p.id;
    oriented += fo;
    assembled += fa;
  }
  std::cout << "u: filament with supports " << oriented << " mm oriented, " << assembled
            << " mm assembled\n";
  EXPECT_LE(oriented, assembled);
}

}  // namespace
}  // namespace polyfab::test
