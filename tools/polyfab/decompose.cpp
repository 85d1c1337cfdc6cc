// polyfab decompose: parse the options, run the facade once, write the folder, print.
#include <polyfab/io/output_folder.h>
#include <polyfab/output/layout.h>
#include <polyfab/polyfab.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "pipeline.h"

namespace polyfab::cli {

namespace {

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct DecomposeArgs {
  PairArgs pair;
  std::string outDir;
  std::string until = "pieces";
  std::string json;
  std::string cuts = "paper";
  std::string labels;
  int threads = 0;
  bool stats = false;
  bool quiet = false;
  bool noTimings = false;
  int quadSize = 1;
  std::string interfaces = "smooth";
  std::string skin = "auto";
  bool keepOpen = false;
  std::string format = "obj";
  double explode = 0.3;
  bool preview = false;
  // The print plan (issue 10): runs when --printer is given.
  fabrication::PrintRequest print;
  bool orient = false;
};

Options facadeOptions(const DecomposeArgs& args, const Progress& progress) {
  Options o;
  o.lattice = args.pair.snap;
  o.until = stageFromString(args.until);
  o.sweep.mode = sweep::cutModeFromString(args.cuts);
  o.mapping.quadSize = args.quadSize;
  if (args.interfaces != "smooth" && args.interfaces != "planar")
    throw InputError("", 0, "unknown --interfaces '" + args.interfaces + "'",
                     "use smooth or planar");
  o.mapping.interfaces =
      args.interfaces == "planar" ? mapping::InterfaceMode::Planar : mapping::InterfaceMode::Smooth;
  o.mapping.skin = mapping::skinModeFromString(args.skin);
  o.mapping.mergeOpenPieces = !args.keepOpen;
  o.threads = args.threads;
  o.progress = progress;
  o.print = fabrication::planOptions(args.print);
  if (o.print && o.until != Stage::Pieces)
    throw InputError("", 0, "--printer plans the pieces, so it needs --until pieces",
                     "drop --until or give --until pieces");
  return o;
}

void checkArgs(const DecomposeArgs& args) {
  args.pair.check();
  if (args.preview && (args.outDir.empty() || args.until == "lattice"))
    throw InputError("", 0, "--preview needs an output folder and cuboids or pieces",
                     "give -o OUTDIR and --until cuboids or pieces");
  if (args.until == "pieces" && args.outDir.empty())
    throw InputError("", 0, "writing pieces needs an output folder",
                     "give -o OUTDIR, or --until cuboids");
  if (args.quadSize < 1) throw InputError("", 0, "--quad-size must be at least 1 lattice cell");
  if (!(args.explode >= 0) || args.explode > 100)
    throw InputError("", 0, "--explode must be between 0 and 100");
  if (args.threads < 0) throw InputError("", 0, "--threads must be positive");
}

void printStats(const Result& r, const std::string& reportText) {
  const auto& d = r.decomposition;
  const auto& s = r.polycube;
  std::cout << "pieces " << d.cuboids.size() << " surface " << d.surfaceCount() << " internal "
            << d.internalCount();
  // A bare mesh has no snapped polycube planes: its polycube is the voxel cells.
  if (r.bare)
    std::cout << " | cells " << r.voxels.dims[0] << "x" << r.voxels.dims[1] << "x"
              << r.voxels.dims[2] << ", " << r.voxels.cellCount << " in the polycube";
  else
    std::cout << " | planes x " << s.planes[0].size() << " y " << s.planes[1].size() << " z "
              << s.planes[2].size();
  std::cout << " | cut planes x " << d.cutPlanes[0].size() << " y " << d.cutPlanes[1].size()
            << " z " << d.cutPlanes[2].size() << " | resolution " << s.resolution << " |";
  const auto report = nlohmann::ordered_json::parse(reportText);
  if (report.contains("print")) {
    const auto& p = report["print"];
    std::cout << " print " << p["pieces_after"] << " pieces (lower bound " << p["lower_bound"]
              << ") on " << p["plates"] << " plates |";
  }
  if (report.contains("timings_ms"))
    for (const auto& [k, v] : report["timings_ms"].items())
      std::cout << " " << k << " " << v.get<double>() << " ms";
  std::cout << "\n";
}

int runDecompose(const DecomposeArgs& args) {
  checkArgs(args);
  OutputOptions out;
  out.pieces.format = output::outputFormatFromString(args.format);
  out.pieces.explode = args.explode;
  out.timings = !args.noTimings;
  out.preview = args.preview;
  out.orient = args.orient;
  out.reportCopy = args.json;
  const Progress progress = progressBar(args.quiet);
  out.pieces.progress = progress;
  // Fail on an unusable output folder before any work.
  if (!args.outDir.empty()) io::OutputFolder probe(args.outDir);

  const Result result = runFacade(args.pair, facadeOptions(args, progress));
  if (!args.labels.empty()) writeLabels(result, args.labels);
  std::string reportText;
  if (!args.outDir.empty()) {
    writeOutputs(result, args.outDir, out);
    reportText = readText(std::filesystem::path(args.outDir) / output::layout::kReport);
  } else {
    reportText = result.report(out.timings);
    if (!args.json.empty()) writeReport(result, args.json, out.timings);
  }
  if (args.stats) printStats(result, reportText);
  if (!args.quiet)
    for (const auto& w : result.warnings) std::cerr << "polyfab: warning: " << w << "\n";
  return 0;
}

}  // namespace

Runner addDecomposeCommand(CLI::App& app) {
  auto args = std::make_shared<DecomposeArgs>();
  addPairArgs(app, args->pair);
  app.add_option("-o,--output", args->outDir, "Output folder (report.json, cuboids.obj, pieces)");
  app.add_option("--until", args->until, "Last stage: lattice, cuboids or pieces")
      ->capture_default_str();
  app.add_option("--cuts", args->cuts,
                 "paper: both planes of every concave edge cut everything; local: only the part of "
                 "the cross-section touching the edge; minimal: one plane per edge, fewest pieces")
      ->capture_default_str();
  app.add_option("--json", args->json, "Also write the report to this file");
  app.add_option("--labels", args->labels,
                 "Write the cuboid labels as an OpenVDB Int32 grid (.vdb)");
  app.add_option("-j,--threads", args->threads, "Worker threads (default: all cores)");
  app.add_flag("--stats", args->stats,
               "Print one Table-1 style line: pieces, surface, internal, "
               "planes and stage times");
  app.add_flag("--no-timings", args->noTimings,
               "Leave timings out of the report (byte-identical "
               "reports across runs)");
  app.add_option("-Q,--quad-size", args->quadSize,
                 "Lattice skin: boundary quads of at most Q lattice cells per side; exact skin "
                 "of a surface pair: interface triangles Q x the cut curve's segments near the "
                 "skin, coarser inward")
      ->capture_default_str();
  app.add_option("--skin", args->skin,
                 "exact: the model's own triangles cut at the cut planes (output follows the "
                 "model); lattice: the paper's resampling on lattice quads (follows the "
                 "resolution); auto: exact unless its pieces do not all close, then lattice")
      ->capture_default_str();
  app.add_flag("--keep-open", args->keepOpen,
               "Exact skin: keep cut pieces that do not close where the input polycube folds "
               "as they are (auto: resample them) instead of merging them with the pieces they "
               "meet there");
  app.add_option("--interfaces", args->interfaces,
                 "smooth: volume map or harmonic extension; planar: flattened cut faces")
      ->capture_default_str();
  app.add_option("-f,--format", args->format, "Per-piece files: obj, stl, ply or 3mf")
      ->capture_default_str();
  app.add_option("--explode", args->explode,
                 "Exploded view offset, relative to the distance from "
                 "the model centre")
      ->capture_default_str();
  app.add_flag("--preview", args->preview,
               "Also render OUTDIR/preview.png (exploded pieces, or the cut polycube)");
  app.add_option("--printer", args->print.printer,
                 "Plan the print: WxDxH in mm or prusa-mk4, prusa-mini, bambu-x1, ender3, "
                 "voron-350 (merged pieces that fit, poses, supports, plates, pieces.3mf)");
  app.add_option("--units", args->print.units, "Model units with --printer: mm, cm, m or in")
      ->capture_default_str();
  app.add_option("--model-size", args->print.modelSize,
                 "With --printer: scale the model so its longest side is this many mm");
  app.add_option("--clearance", args->print.clearance,
                 "With --printer: mm kept free around every piece")
      ->capture_default_str();
  app.add_option("--merge", args->print.merge,
                 "With --printer: free (connected clusters), box (lattice boxes) or none")
      ->capture_default_str();
  app.add_option("--min-thickness", args->print.minThickness,
                 "With --printer: thinner pieces (mm) are merged into a neighbour")
      ->capture_default_str();
  app.add_option("--overhang", args->print.overhang,
                 "With --printer: faces overhanging more than this (degrees from vertical) need "
                 "support")
      ->capture_default_str();
  app.add_flag("--orient", args->orient,
               "With --printer: write OUTDIR/print/piece_NNN in print pose on the plates "
               "(default: assembled, in mm)");
  app.add_flag("-q,--quiet", args->quiet, "No progress bar, no warnings");
  return [args] { return runDecompose(*args); };
}

}  // namespace polyfab::cli
