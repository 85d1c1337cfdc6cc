// The print plan against the mapping it follows, on the same inputs (issue 10: the plan must not
// dominate, <= 1x the mapping time at default settings):
//   plan/mapping   mapPieces on the paper-mode decomposition (one piece per cuboid)
//   plan/engine    makePlan on those pieces: --model-size 300, printer 180x180x180, merge free
// Both per (input, R) in one process, so their ratio is measured on one machine state.
//   plan/shared/<pair>  the facade at default settings (exact skin, default resolution) on the
//                       shared pairs (../shared/data; skipped where absent) with that printer and
//                       the model scaled to 300 mm: counters mapping_ms and plan_ms (the stages'
//                       own times, summed over the iterations) and plan_over_mapping, their ratio
//                       (the issue's <= 1x)
//   plan/default/<pair> the same with the plan's own defaults: model units as mm, the prusa-mk4
//                       preset (most shared models then fit whole: the cheap case)
//   plan/many/<model>-<cells>  a bare mesh at fine voxels (a thousand pieces and more, as tet
//                       pairs like the paper's angel give), 300 mm on a prusa-mk4: cut_ms (the
//                       exact cuts), plan_ms, plan_over_cut; seconds per iteration, so not in
//                       the smoke runs (their filter is /64/)
#include <polyfab/examples/bare_examples.h>
#include <polyfab/fabrication/plan.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/polyfab.h>

#include <filesystem>
#include <memory>
#include <tuple>

#include "bench_support.h"

namespace polyfab::bench {
namespace {

struct PlanCase {
  std::string input;
  int resolution = 0;
  sweep::Decomposition decomposition;
  std::unique_ptr<mapping::Pieces> pieces;
};

PlanCase& planCase(const std::string& name, int r) {
  static std::unique_ptr<PlanCase> current;
  if (!current || current->input != name || current->resolution != r) {
    current.reset();
    current = std::make_unique<PlanCase>();
    current->input = name;
    current->resolution = r;
    current->decomposition = sweep::decompose(*prepare(name, r, true).lattice);
  }
  return *current;
}

double mapStage(const std::string& name, int r, Counters& counters) {
  PlanCase& c = planCase(name, r);
  const Prepared& p = prepare(name, r, true);
  auto pieces = std::make_unique<mapping::Pieces>();
  const double t = seconds([&] {
    *pieces = mapping::mapPieces(input(name).pair, p.snapped, *p.lattice, c.decomposition);
  });
  counters.pieces = double(pieces->pieces.size());
  counters.extra["vertices"] = double(pieces->points.size());
  c.pieces = std::move(pieces);
  return t;
}

double planStage(const std::string& name, int r, Counters& counters) {
  PlanCase& c = planCase(name, r);
  if (!c.pieces) {
    Counters ignored;
    mapStage(name, r, ignored);
  }
  fabrication::PlanOptions options;
  options.printer = fabrication::parsePrinter("180x180x180");
  options.scale.modelSize = 300;
  fabrication::Plan plan;
  const double t =
      seconds([&] { plan = fabrication::makePlan(*c.pieces, c.decomposition, options); });
  counters.pieces = double(plan.piecesBefore);
  counters.extra["pieces_after"] = double(plan.pieces.size());
  counters.extra["lower_bound"] = double(plan.lowerBound);
  counters.extra["plates"] = double(plan.plates);
  return t;
}

struct SharedPair {
  std::string name, model, polycube;  // paths relative to the shared data folder
};

const std::vector<SharedPair>& sharedPairs() {
  static const std::vector<SharedPair> pairs = {
      {"bunny", "cherchi2016/bunny/model_out.mesh", "cherchi2016/bunny/polycube_out.mesh"},
      {"hand", "cherchi2016/hand/model_out.mesh", "cherchi2016/hand/polycube_out.mesh"},
      {"asm_in", "cherchi2016/asm/model_in.mesh", "cherchi2016/asm/polycube_in.mesh"},
      {"asm_out", "cherchi2016/asm/model_out.mesh", "cherchi2016/asm/polycube_out.mesh"},
      {"kitty-tet", "huang2014/kitty-tet/orig.tet.vtk", "huang2014/kitty-tet/polycube.tet.vtk"},
      {"kitty", "huang2014/kitty/orig.obj", "huang2014/kitty/polycube.obj"},
      {"fandisk", "huang2014/fandisk/orig.obj", "huang2014/fandisk/polycube.obj"},
      {"rockerArm", "huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj"}};
  return pairs;
}

double stageMs(const Result& r, const std::string& stage) {
  for (const auto& [name, ms] : r.timingsMs)
    if (name == stage) return ms;
  return 0;
}

// Runs @a run (the facade) for every iteration, and sets the counters <stage>_ms and plan_ms
// (the stages' own times, averaged), plan_over_<stage>, pieces and pieces_after (of the last).
template <typename Run>
Result timePlan(benchmark::State& state, const std::string& stage, Run&& run) {
  double stageTotal = 0, planMs = 0;
  Result r;
  for (auto _ : state) {
    r = run();
    stageTotal += stageMs(r, stage);
    planMs += stageMs(r, "plan");
  }
  const double n = double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters[stage + "_ms"] = stageTotal / n;
  state.counters["plan_ms"] = planMs / n;
  state.counters["plan_over_" + stage] = stageTotal > 0 ? planMs / stageTotal : 0;
  state.counters["pieces"] = double(r.plan ? r.plan->piecesBefore : 0);
  state.counters["pieces_after"] = double(r.plan ? r.plan->pieces.size() : 0);
  return r;
}

// The facade on one shared pair, read once; mapping and plan times from the same runs.
// @a scaled: the model scaled to 300 mm on a 180 mm printer (pieces must be merged and split
// for real); else the literal defaults, model units as mm and a preset printer.
void sharedPlan(benchmark::State& state, const SharedPair& pair, bool scaled) {
  namespace fs = std::filesystem;
  const fs::path root = POLYFAB_BENCH_DATA;
  const fs::path model = root / pair.model, polycube = root / pair.polycube;
  std::error_code ec;
  if (!fs::exists(model, ec) || !fs::exists(polycube, ec)) {
    state.SkipWithError(("shared pair absent: " + model.string()).c_str());
    return;
  }
  const vdbcore::MeshPair input = readPair(model, polycube);
  Options options;
  options.print.emplace();
  options.print->printer = fabrication::parsePrinter(scaled ? "180x180x180" : "prusa-mk4");
  if (scaled) options.print->scale.modelSize = 300;
  const Result r = timePlan(state, "mapping", [&] { return decompose(input, options); });
  state.counters["lower_bound"] = double(r.plan ? r.plan->lowerBound : 0);
}

// A bare mesh (the shared bunny, or a synthetic one where the name has no '/') cut at @a cells
// voxels along its longest side and planned: the plan's time against the cuts'.
void manyPlan(benchmark::State& state, const std::string& model, int cells) {
  namespace fs = std::filesystem;
  io::TriMesh mesh;
  if (model.find('/') != std::string::npos) {
    const fs::path path = fs::path(POLYFAB_BENCH_DATA) / model;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      state.SkipWithError(("shared model absent: " + path.string()).c_str());
      return;
    }
    mesh = readSurface(path);
  } else {
    mesh = examples::makeBareExample(model);
  }
  Options options;
  options.voxel.cells = cells;
  options.print.emplace();
  options.print->printer = fabrication::parsePrinter("prusa-mk4");
  options.print->scale.modelSize = 300;
  const Result r = timePlan(state, "cut", [&] { return decomposeMesh(mesh, options); });
  state.counters["search_nodes"] = double(r.plan ? r.plan->searchNodes : 0);
}

void registerPlan() {
  const std::vector<std::tuple<std::string, std::string, int>> many = {
      {"bunny", "cherchi2016/bunny/model_out.mesh", 20},
      {"bunny", "cherchi2016/bunny/model_out.mesh", 24},
      {"blob", "blob", 16}};
  for (const auto& [name, model, cells] : many)
    benchmark::RegisterBenchmark(
        ("plan/many/" + name + "-" + std::to_string(cells)).c_str(),
        [model = model, cells = cells](benchmark::State& state) { manyPlan(state, model, cells); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(1);
  for (const bool scaled : {true, false})
    for (const SharedPair& pair : sharedPairs())
      benchmark::RegisterBenchmark(
          ((scaled ? "plan/shared/" : "plan/default/") + pair.name).c_str(),
          [&pair, scaled](benchmark::State& state) { sharedPlan(state, pair, scaled); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  const std::vector<std::string> inputs = {"bunny", "hand", "asm_out", "random:7"};
  const std::vector<int> rs = {64, 128, 256, 512};
  registerStage("plan", "mapping", false, mapStage, inputs, rs);
  registerStage("plan", "engine", false, planStage, inputs, rs);
}

}  // namespace
}  // namespace polyfab::bench

int main(int argc, char** argv) {
  polyfab::bench::registerPlan();
  return polyfab::bench::runMain(argc, argv);
}
