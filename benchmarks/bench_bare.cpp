// A bare closed mesh end to end (read, check, voxel polycube, sweep, planar cuts, checks, write)
// against reading the same input and writing the same pieces alone, in one process. The input is
// the bunny's model surface (../shared/data) or, where absent, the blob example, midpoint-
// subdivided to at least ARG thousand triangles. Per-stage times and peak memory as counters.
#include <benchmark/benchmark.h>
#include <polyfab/examples/bare_examples.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/polyfab.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <map>

#include "bench_support.h"

namespace {

namespace fs = std::filesystem;
using namespace polyfab;

// The input as an OBJ file of at least @a thousands thousand triangles, written once.
fs::path inputFile(int thousands, std::string& name, std::size_t& triangles) {
  static std::map<int, std::pair<fs::path, std::size_t>> made;
  const fs::path bunny = fs::path(POLYFAB_BENCH_DATA) / "cherchi2016/bunny/model_out.mesh";
  name = fs::exists(bunny) ? "bunny" : "blob";
  auto it = made.find(thousands);
  if (it == made.end()) {
    io::TriMesh mesh =
        fs::exists(bunny) ? polyfab::readSurface(bunny) : examples::makeBareExample("blob");
    while (mesh.triangles.size() < std::size_t(thousands) * 1000)
      mesh.triangles = bench::subdivideTriangles(mesh.triangles, {&mesh.points});
    std::vector<std::vector<int>> faces;
    for (const auto& t : mesh.triangles) faces.push_back({t[0], t[1], t[2]});
    const fs::path path =
        fs::temp_directory_path() / ("polyfab_bench_bare_" + std::to_string(thousands) + ".obj");
    io::writeMesh(path, mesh.points, faces);
    it = made.emplace(thousands, std::make_pair(path, mesh.triangles.size())).first;
  }
  triangles = it->second.second;
  return it->second.first;
}

double peakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

Options bareOptions() {
  Options options;
  options.voxel.cells = 12;
  return options;
}

void BM_BareEndToEnd(benchmark::State& state) {
  std::string name;
  std::size_t triangles = 0;
  const fs::path input = inputFile(int(state.range(0)), name, triangles);
  const fs::path out = fs::temp_directory_path() / "polyfab_bench_bare_out";
  std::map<std::string, double> stageMs;
  std::size_t pieces = 0;
  for (auto _ : state) {
    fs::remove_all(out);
    const Result r = decomposeMesh(input, bareOptions());
    const auto start = std::chrono::steady_clock::now();
    OutputOptions o;
    o.timings = false;
    writeOutputs(r, out, o);
    stageMs["write"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    for (const auto& [stage, ms] : r.timingsMs) stageMs[stage] = ms;
    pieces = r.pieces.size();
  }
  for (const auto& [stage, ms] : stageMs) state.counters[stage + "_ms"] = ms;
  state.counters["triangles"] = double(triangles);
  state.counters["pieces"] = double(pieces);
  state.counters["peak_rss_MiB"] = peakRssMiB();
  state.SetLabel(name);
}

// The same bytes in and out, nothing between: read the OBJ, write the pieces computed once.
void BM_BareReadWriteOnly(benchmark::State& state) {
  std::string name;
  std::size_t triangles = 0;
  const fs::path input = inputFile(int(state.range(0)), name, triangles);
  const fs::path out = fs::temp_directory_path() / "polyfab_bench_bare_rw";
  const Result r = decomposeMesh(input, bareOptions());
  OutputOptions o;
  o.timings = false;
  for (auto _ : state) {
    fs::remove_all(out);
    benchmark::DoNotOptimize(polyfab::readSurface(input));
    writeOutputs(r, out, o);
  }
  state.counters["triangles"] = double(triangles);
  state.SetLabel(name);
}

BENCHMARK(BM_BareEndToEnd)
    ->Arg(64)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_BareReadWriteOnly)
    ->Arg(64)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
