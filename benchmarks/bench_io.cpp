// Read throughput per format against a bare pass over the same bytes (issue 9):
//   read/<format>/<k>      readMeshFromMemory() on the file's bytes, one thread and all threads
//   file/<format>/<k>      readMesh() from the file (page cache warm: mmap + parse)
//   memchr/<format>/<k>    counting the lines of the same bytes with memchr (the floor)
// <size> 64 (small) or 1024 (about 1 M elements): the U example, refined and subdivided, its
// surface written as OBJ, OFF, PLY and STL and its tet volume as MEDIT and VTK into a temp folder.
// bytes_per_second is the file's bytes per second; the ratio read / memchr of one format and size
// in one run is the figure of issue 9 (target: within 20x, >= 200 MB/s per thread for OBJ).
#include <benchmark/benchmark.h>
#include <polyfab/examples/examples.h>
#include <polyfab/io/mesh_io.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "bench_support.h"

namespace polyfab::bench {
namespace {

namespace fs = std::filesystem;
using io::MeshFormat;

const char* const kFormats[] = {"obj", "off", "ply", "stl", "mesh", "vtk"};

struct Input {
  fs::path path;
  std::string bytes;
};

fs::path folder() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("polyfab_bench_io_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void writeOff(const fs::path& path, const io::Mesh& m) {
  std::ostringstream out;
  out.precision(17);
  out << "OFF\n" << m.points.size() << ' ' << m.faces.size() << " 0\n";
  for (const auto& p : m.points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for (const auto& f : m.faces) {
    out << f.size();
    for (int v : f) out << ' ' << v;
    out << '\n';
  }
  std::ofstream(path) << out.str();
}

/// Midpoint subdivision of a polygon surface, fanned into triangles first.
io::Mesh subdivide(const io::Mesh& mesh) {
  std::vector<std::array<int, 3>> triangles;
  for (const auto& f : mesh.faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) triangles.push_back({f[0], f[k], f[k + 1]});
  io::Mesh out;
  out.points = mesh.points;
  for (const auto& t : bench::subdivideTriangles(triangles, {&out.points}))
    out.faces.push_back({t[0], t[1], t[2]});
  return out;
}

/// The input of @a format at @a size: 64 = the U example at refinement 8 (3.8 k surface
/// triangles, 21 k tets), 1024 = refinement 32 (surface subdivided twice: 0.98 M triangles;
/// 1.4 M tets), generated once per run. The model is warped, so coordinates are not integers.
const Input& input(const std::string& format, int size) {
  static std::map<std::pair<std::string, int>, Input> cache;
  auto it = cache.find({format, size});
  if (it != cache.end()) return it->second;
  examples::ExampleOptions options;
  options.refine = size >= 1024 ? 32 : 8;
  const examples::ExamplePair ex = examples::makeExample("u", options);
  Input in;
  in.path = folder() / ("u" + std::to_string(size) + "." + format);
  if (format == "mesh" || format == "vtk") {
    io::Mesh tets = ex.modelVolume;
    tets.faces.clear();
    io::writeVolumeMesh(in.path, tets);
  } else {
    io::Mesh surface = ex.modelSurface;
    for (int level = 0; size >= 1024 && level < 2; ++level) surface = subdivide(surface);
    if (format == "off")
      writeOff(in.path, surface);
    else
      io::writeMesh(in.path, surface.points, surface.faces);
  }
  std::ifstream file(in.path, std::ios::binary);
  in.bytes.assign(std::istreambuf_iterator<char>(file), {});
  return cache.emplace(std::make_pair(format, size), std::move(in)).first->second;
}

void countLines(benchmark::State& state, const std::string& format, int k) {
  const Input& in = input(format, k);
  std::size_t lines = 0;
  for (auto _ : state) {
    lines = 0;
    const char* p = in.bytes.data();
    const char* end = p + in.bytes.size();
    while ((p = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p))))) {
      ++lines;
      ++p;
    }
    benchmark::DoNotOptimize(lines);
  }
  state.SetBytesProcessed(std::int64_t(state.iterations() * in.bytes.size()));
  state.counters["MB"] = double(in.bytes.size()) / 1e6;
  state.SetLabel(std::to_string(lines) + " lines");  // labels, not counters: CSV needs one set
}

void read(benchmark::State& state, const std::string& format, int k, bool fromFile, int threads) {
  const Input& in = input(format, k);
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  threads);
  const MeshFormat f = io::formatFromPath(in.path);
  std::size_t elements = 0;
  for (auto _ : state) {
    const io::Mesh mesh = fromFile ? io::readMesh(in.path) : io::readMeshFromMemory(in.bytes, f);
    elements = mesh.faces.size() + mesh.tets.size();
    benchmark::DoNotOptimize(elements);
  }
  state.SetBytesProcessed(std::int64_t(state.iterations() * in.bytes.size()));
  state.counters["MB"] = double(in.bytes.size()) / 1e6;
  state.SetLabel(std::to_string(elements) + " elements");
}

void registerIo() {
  const int sizes[] = {64, 1024};
  for (int k : sizes)
    for (const char* fmt : kFormats) {
      const std::string format = fmt, size = std::to_string(k);
      benchmark::RegisterBenchmark(("memchr/" + format + "/" + size + "/").c_str(),
                                   [=](benchmark::State& s) { countLines(s, format, k); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("read/" + format + "/" + size + "/threads:1").c_str(),
                                   [=](benchmark::State& s) { read(s, format, k, false, 1); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("read/" + format + "/" + size + "/threads:all").c_str(),
                                   [=](benchmark::State& s) { read(s, format, k, false, 0); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("file/" + format + "/" + size + "/threads:all").c_str(),
                                   [=](benchmark::State& s) { read(s, format, k, true, 0); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
}

}  // namespace
}  // namespace polyfab::bench

int main(int argc, char** argv) {
  polyfab::bench::registerIo();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ignored;
  std::filesystem::remove_all(polyfab::bench::folder(), ignored);
  return 0;
}
