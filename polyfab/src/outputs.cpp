// writeOutputs: the output folder, written all or nothing.
#include <polyfab/fabrication/soup.h>
#include <polyfab/fabrication/threemf.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/io/output_folder.h>
#include <polyfab/output/cuboids.h>
#include <polyfab/output/layout.h>
#include <polyfab/output/output.h>
#include <polyfab/output/render.h>
#include <polyfab/polyfab.h>
#include <tbb/task_group.h>

#include <chrono>

#include "report_json.h"

namespace polyfab {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void writeJsonFile(const std::filesystem::path& path, const nlohmann::ordered_json& json) {
  io::writeFileAtomically(path, [&](std::ostream& out) { out << json.dump(2) << "\n"; });
}

// piece_NNN.3mf per mapped piece (model units taken as mm): its closed triangle surface.
void writePieces3mf(const mapping::Pieces& pieces, io::OutputFolder& folder) {
  for (std::size_t i = 0; i < pieces.pieces.size(); ++i) {
    const int id = pieces.pieces[i].id;
    fabrication::PieceSoup soup = fabrication::clusterSoup(pieces, {int(i)});
    fabrication::write3mf(
        folder.file(output::pieceFileName(id, output::OutputFormat::ThreeMf)).string(),
        {fabrication::ThreeMfObject(output::pieceName(id), std::move(soup.points),
                                    std::move(soup.triangles))});
  }
}

// The plan's pieces as files (mm) in @a dir (which exists): in print pose with @c orient, else
// assembled.
void writePlanPieces(const fabrication::Plan& plan, const std::filesystem::path& dir,
                     const OutputOptions& options) {
  for (const auto& p : plan.pieces) {
    const std::vector<Eigen::Vector3d> points =
        options.orient ? plan.posedPoints(p.id) : p.mesh.points;
    const std::filesystem::path file = dir / output::pieceFileName(p.id, options.pieces.format);
    if (options.pieces.format == output::OutputFormat::ThreeMf) {
      fabrication::write3mf(file.string(), {fabrication::ThreeMfObject(output::pieceName(p.id),
                                                                       points, p.mesh.triangles)});
      continue;
    }
    std::vector<std::vector<int>> faces;
    faces.reserve(p.mesh.triangles.size());
    for (const auto& t : p.mesh.triangles) faces.push_back({t[0], t[1], t[2]});
    io::WriteOptions w;
    w.comment = output::pieceName(p.id) + " of the print plan, mm, " +
                (options.orient ? "print pose" : "assembled");
    io::writeMesh(file, points, faces, w);
  }
}

}  // namespace

std::vector<std::string> writeOutputs(const Result& result, const std::filesystem::path& outdir,
                                      const OutputOptions& options) {
  if (result.reached == Stage::Lattice)
    throw InputError("", 0, "the result stopped at the lattice: there are no cuboids to write",
                     "decompose with until = cuboids or pieces");
  io::OutputFolder folder(outdir);
  nlohmann::ordered_json report = detail::reportJson(result, options.timings);
  // Write times join the report's timings (present unless options.timings is false).
  auto addTiming = [&](const char* name, double ms) {
    if (options.timings) report["timings_ms"][name] = detail::round3(ms);
  };
  if (result.reached == Stage::Pieces) {
    const auto start = Clock::now();
    output::writePieces(folder.staging(), result.mapped, options.pieces);
    if (options.pieces.format == output::OutputFormat::ThreeMf && options.pieces.perPiece)
      writePieces3mf(result.mapped, folder);
    const double ms = msSince(start);
    auto& pieces = report["pieces"];
    for (std::size_t i = 0; i < result.pieces.size(); ++i)
      pieces[i]["file"] = output::pieceFileName(result.pieces[i].id, options.pieces.format);
    report["parameters"]["format"] = output::toString(options.pieces.format);
    report["parameters"]["explode"] = options.pieces.explode;
    addTiming("write_pieces", ms);
  }
  if (result.plan) {
    const auto start = Clock::now();
    const fabrication::Plan& plan = *result.plan;
    report["print"]["piece_files"] = options.orient ? "print pose" : "assembled";
    // One 3MF per plate: what a slicer takes as one job (pieces.3mf holds every plate).
    auto& plates = report["print"]["plate_files"] = nlohmann::ordered_json::array();
    for (int k = 0; k < plan.plates; ++k) plates.push_back(output::layout::plateFileName(k));
    // Every file on its own, so on any thread: lib3mf spends ~1 s per million triangles.
    const std::filesystem::path printFolder = folder.file(output::layout::kPlanFolder);
    std::filesystem::create_directories(printFolder);  // before the plates and pieces in it
    tbb::task_group files;
    const std::string all = folder.file(output::layout::kPlan3mf).string();
    files.run([&] { fabrication::writePlan3mf(plan, all); });
    files.run([&] { writePlanPieces(plan, printFolder, options); });
    for (int k = 0; k < plan.plates; ++k)
      files.run([&, k] {
        fabrication::writePlate3mf(plan, k, folder.file(output::layout::plateFileName(k)).string());
      });
    files.wait();
    addTiming("write_print", msSince(start));
  }
  // A bare mesh's cuboids live in its rotated lattice frame, which cuboids.obj cannot express.
  if (options.cuboids && !result.bare) {
    const auto start = Clock::now();
    output::writeCuboids(folder.file(output::layout::kCuboids), result.polycube,
                         result.decomposition);
    addTiming("write", msSince(start));
  }
  if (options.timings) {
    // The total goes last and covers the writes too.
    auto& timings = report["timings_ms"];
    double total = 0;
    for (const auto& [name, ms] : timings.items())
      if (name != "total") total += ms.get<double>();
    timings.erase("total");
    timings["total"] = detail::round3(total);
  }
  if (options.report) writeJsonFile(folder.file(output::layout::kReport), report);
  if (options.preview) {
    // Rendered from the staging folder, so a failed render leaves no output either.
    const auto image =
        output::renderDecomposition(folder.staging(),
                                    result.reached == Stage::Pieces ? output::RenderView::Exploded
                                                                    : output::RenderView::Polycube,
                                    {});
    output::writePng(folder.file(output::layout::kPreview), image);
  }
  if (!options.reportCopy.empty()) writeJsonFile(options.reportCopy, report);
  return folder.commit(output::isOutputName);  // nothing of an earlier run left beside these
}

void writeReport(const Result& result, const std::filesystem::path& path, bool timings) {
  writeJsonFile(path, detail::reportJson(result, timings));
}

void writeLabels(const Result& result, const std::filesystem::path& path) {
  if (result.reached == Stage::Lattice)
    throw InputError("", 0, "the result stopped at the lattice: there are no cuboid labels",
                     "decompose with until = cuboids or pieces");
  sweep::writeLabelGrid(result.lattice, result.decomposition, path.string());
}

}  // namespace polyfab
