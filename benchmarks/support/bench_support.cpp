#include "bench_support.h"

#include <polyfab/examples/examples.h>
#include <synthetic.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

namespace polyfab::bench {

namespace fs = std::filesystem;

namespace {

fs::path dataRoot() {
  if (const char* env = std::getenv("POLYFAB_SHARED_DATA")) return env;
  return POLYFAB_BENCH_DATA;
}

struct PairFiles {
  const char* model;
  const char* polycube;
};

const std::map<std::string, PairFiles>& sharedPairs() {
  static const std::map<std::string, PairFiles> pairs = {
      {"bunny", {"cherchi2016/bunny/model_out.mesh", "cherchi2016/bunny/polycube_out.mesh"}},
      {"hand", {"cherchi2016/hand/model_out.mesh", "cherchi2016/hand/polycube_out.mesh"}},
      {"asm_out", {"cherchi2016/asm/model_out.mesh", "cherchi2016/asm/polycube_out.mesh"}},
      {"asm_in", {"cherchi2016/asm/model_in.mesh", "cherchi2016/asm/polycube_in.mesh"}},
      // Surface pairs whose input polycubes fold (bench_exact's exact_merge).
      {"kitty", {"huang2014/kitty/orig.obj", "huang2014/kitty/polycube.obj"}},
      {"rockerArm", {"huang2014/rockerArm/orig.obj", "huang2014/rockerArm/polycube.obj"}},
  };
  return pairs;
}

Input load(const std::string& name) {
  Input in;
  in.name = name;
  if (name == "boxes") {
    // 12 random boxes in a 16^3 grid (seed 1), scaled up by the snap to each resolution.
    in.pair = baseline::pairFromCells(baseline::randomBoxUnion(1, 12, 16));
    return in;
  }
  const auto it = sharedPairs().find(name);
  if (it == sharedPairs().end()) {
    try {  // a synthetic example pair, volume (tets) like the cherchi2016 hex pairs
      const examples::ExamplePair ex = examples::makeExample(name);
      in.pair = vdbcore::makePair(ex.modelVolume, ex.polycubeVolume);
    } catch (const std::exception& e) {
      in.missing = "unknown input " + name + ": " + e.what();
    }
    return in;
  }
  const fs::path model = dataRoot() / it->second.model, polycube = dataRoot() / it->second.polycube;
  std::error_code ec;
  if (!fs::exists(model, ec) || !fs::exists(polycube, ec)) {
    in.missing = (fs::exists(model, ec) ? polycube : model).string() +
                 " is absent (../shared/data is not there); skipped";
    return in;
  }
  try {
    in.pair = vdbcore::loadPair(model, polycube);
  } catch (const std::exception& e) {
    in.missing = std::string("cannot load ") + polycube.string() + ": " + e.what();
  }
  return in;
}

struct Registered {
  std::string stage, impl;
  bool isBaseline;
  StageBody body;
  std::vector<std::string> inputs;  ///< empty: inputNames()
  std::vector<int> resolutions;     ///< empty: resolutions()
  bool covers(const std::string& name, int r) const {
    const auto& ins = inputs.empty() ? inputNames() : inputs;
    const auto& rs = resolutions.empty() ? polyfab::bench::resolutions() : resolutions;
    return std::find(ins.begin(), ins.end(), name) != ins.end() &&
           std::find(rs.begin(), rs.end(), r) != rs.end();
  }
};

std::vector<Registered>& registry() {
  static std::vector<Registered> r;
  return r;
}

std::string gib(std::uint64_t bytes) {
  std::ostringstream s;
  s.precision(3);
  s << double(bytes) / double(1ull << 30) << " GiB";
  return s.str();
}

void runStage(benchmark::State& state, const Registered& r, const std::string& name,
              int resolution) {
  const Input& in = input(name);
  if (!in.missing.empty()) {
    state.SkipWithError(in.missing.c_str());
    return;
  }
  if (r.isBaseline) {
    const std::string refusal = baselineRefusal(prepare(name, resolution).snapped);
    if (!refusal.empty()) {
      state.SkipWithError(refusal.c_str());
      return;
    }
  }
  Counters counters;
  double total = 0;
  std::int64_t runs = 0;
  const std::uint64_t rssBefore = peakRssBytes();
  for (auto _ : state) {
    const double t = r.body(name, resolution, counters);
    state.SetIterationTime(t);
    total += t;
    ++runs;
  }
  state.counters["R"] = resolution;
  state.counters["voxels"] = counters.voxels;
  state.counters["voxels_per_s"] = total > 0 ? counters.voxels * double(runs) / total : 0;
  state.counters["bytes"] = counters.bytes;
  state.counters["maxrss_delta"] = double(peakRssBytes() - rssBefore);
  state.counters["planes"] = counters.planes;
  state.counters["pieces"] = counters.pieces;
  if (counters.queries > 0)
    state.counters["queries_per_s"] = total > 0 ? counters.queries * double(runs) / total : 0;
  for (const auto& [name, value] : counters.extra) state.counters[name] = value;
}

}  // namespace

const std::vector<std::string>& inputNames() {
  static const std::vector<std::string> names = {"bunny", "hand", "asm_out", "asm_in", "boxes"};
  return names;
}

const Input& input(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Input>> cache;
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<Input>(load(name));
  return *slot;
}

const std::vector<int>& resolutions() {
  static const std::vector<int> r = {64, 128, 256, 512, 1024, 2048, 4096};
  return r;
}

Prepared& prepare(const std::string& name, int resolution, bool lattice, bool dense, bool edges) {
  static std::unique_ptr<Prepared> current;
  if (!current || current->input != name || current->resolution != resolution) {
    current.reset();  // free the previous artefacts before building the next
    current = std::make_unique<Prepared>();
    current->input = name;
    current->resolution = resolution;
    vdbcore::SnapOptions snap;
    snap.resolution = resolution;
    current->snapped = vdbcore::snapPolycube(input(name).pair, snap);
  }
  if (lattice && !current->lattice) current->lattice = vdbcore::rasterize(current->snapped);
  if ((dense || edges) && !current->dense) current->dense = baseline::voxelize(current->snapped);
  if (edges && !current->edges) current->edges = baseline::findConcaveEdges(*current->dense);
  return *current;
}

std::uint64_t baselineBytes(const vdbcore::SnappedPolycube& snapped) {
  std::uint64_t planes = 0;
  for (const auto& p : snapped.planes)
    planes += std::uint64_t(p.back().lattice - p.front().lattice + 1);
  return baseline::denseBytes(snapped) + planes;
}

std::string baselineRefusal(const vdbcore::SnappedPolycube& snapped) {
  double budgetGib = 8;
  if (const char* env = std::getenv("POLYFAB_BENCH_BASELINE_GIB")) budgetGib = std::atof(env);
  int maxR = 0;
  if (const char* env = std::getenv("POLYFAB_BENCH_BASELINE_MAX_R")) maxR = std::atoi(env);
  const std::uint64_t need = baselineBytes(snapped);
  const auto budget = std::uint64_t(budgetGib * double(1ull << 30));
  const std::string needs = " needs=" + std::to_string(need) + " (" + gib(need) + ")";
  if (need > budget)
    return "baseline not run: the dense array does not fit the " + gib(budget) + " budget;" + needs;
  if (maxR > 0 && snapped.resolution > maxR)
    return "baseline not run: R above POLYFAB_BENCH_BASELINE_MAX_R=" + std::to_string(maxR) +
           " (time budget);" + needs;
  return {};
}

std::uint64_t peakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return std::uint64_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

void registerStage(const std::string& stage, const std::string& impl, bool isBaseline,
                   StageBody body, std::vector<std::string> inputs, std::vector<int> resolutions) {
  registry().push_back(
      {stage, impl, isBaseline, std::move(body), std::move(inputs), std::move(resolutions)});
}

void registerAll() {
  // Every (input, R) any stage asks for, in input order then increasing R.
  std::vector<std::string> names = inputNames();
  std::vector<int> rs = resolutions();
  for (const Registered& r : registry()) {
    for (const std::string& name : r.inputs)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    rs.insert(rs.end(), r.resolutions.begin(), r.resolutions.end());
  }
  std::sort(rs.begin(), rs.end());
  rs.erase(std::unique(rs.begin(), rs.end()), rs.end());
  for (const std::string& name : names)
    for (int resolution : rs)
      for (const Registered& r : registry())
        if (r.covers(name, resolution))
          benchmark::RegisterBenchmark(
              (r.stage + "/" + r.impl + "/" + name + "/" + std::to_string(resolution)).c_str(),
              [&r, name, resolution](benchmark::State& state) {
                runStage(state, r, name, resolution);
              })
              ->UseManualTime()
              ->Unit(benchmark::kMillisecond);
}

int runMain(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("baseline", "dense array + per-voxel sweeps + BFS, single thread");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

std::size_t cutPlaneCount(const sweep::Decomposition& d) {
  std::size_t n = 0;
  for (const auto& p : d.cutPlanes) n += p.size();
  return n;
}

std::vector<std::array<int, 3>> subdivideTriangles(
    const std::vector<std::array<int, 3>>& triangles,
    const std::vector<std::vector<Eigen::Vector3d>*>& attributes) {
  if (attributes.empty()) return triangles;
  std::map<std::pair<int, int>, int> mid;
  const auto midpoint = [&](int a, int b) {
    const auto [slot, fresh] = mid.try_emplace(std::minmax(a, b), int(attributes[0]->size()));
    if (fresh)
      for (auto* values : attributes) values->push_back(((*values)[a] + (*values)[b]) / 2);
    return slot->second;
  };
  std::vector<std::array<int, 3>> out;
  out.reserve(4 * triangles.size());
  for (const auto& t : triangles) {
    const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
    out.push_back({t[0], a, c});
    out.push_back({t[1], b, a});
    out.push_back({t[2], c, b});
    out.push_back({a, b, c});
  }
  return out;
}

}  // namespace polyfab::bench
