#pragma once
// Shared pieces of the benchmark executables: the inputs (cherchi2016 pairs from ../shared/data,
// loaded once per process, and synthetic box unions built in code), the resolutions, the staged
// artefacts of one (input, resolution) kept across consecutive benchmarks, the baseline's memory
// budget, and the registration of one benchmark per (stage, implementation, input, resolution).

#include <baseline.h>
#include <benchmark/benchmark.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice.h>
#include <polyfab/vdbcore/pair.h>
#include <polyfab/vdbcore/snap.h>

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace polyfab::bench {

/// One input pair. Unavailable inputs say why in @c missing.
struct Input {
  std::string name;
  std::string missing;  ///< empty when available
  vdbcore::MeshPair pair;
};

/// "bunny", "hand", "asm_out", "asm_in" (cherchi2016), "kitty", "rockerArm" (huang2014 surface
/// pairs) and "boxes" (synthetic, always there).
const std::vector<std::string>& inputNames();
/// The input called @a name, read or built on first use and kept for the process. Besides
/// inputNames(), the examples of vdbcore/examples.h ("random:7", "stairs", ...) as volume pairs.
const Input& input(const std::string& name);

/// Lattice resolutions benchmarked: 64, 128, ..., 4096.
const std::vector<int>& resolutions();

/// What the stages of one (input, R) produce, built on demand and kept while the next benchmarks
/// use the same (input, R).
struct Prepared {
  std::string input;
  int resolution = 0;
  vdbcore::SnappedPolycube snapped;
  std::optional<vdbcore::Lattice> lattice;
  std::optional<baseline::DenseLattice> dense;
  std::optional<baseline::EdgeSweep> edges;
};
/// The snapped polycube of (@a name, @a R), plus the lattice, the dense array and its edge sweep
/// where asked for. Frees the previous (input, R)'s artefacts when the key changes.
Prepared& prepare(const std::string& name, int resolution, bool lattice = false, bool dense = false,
                  bool edges = false);

/// Bytes the baseline needs at this snap: the dense array plus its cut flags.
std::uint64_t baselineBytes(const vdbcore::SnappedPolycube& snapped);
/// Empty when the baseline may run; else why not, with "needs=<bytes>" for the report. The
/// budget is 8 GiB (POLYFAB_BENCH_BASELINE_GIB overrides it); POLYFAB_BENCH_BASELINE_MAX_R caps
/// the resolution to bound the run time.
std::string baselineRefusal(const vdbcore::SnappedPolycube& snapped);

/// Peak resident set of the process so far (getrusage ru_maxrss), in bytes.
std::uint64_t peakRssBytes();

/// Wall-clock seconds of @a work.
template <typename F>
double seconds(F&& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// What one benchmark iteration reports besides its time.
struct Counters {
  double voxels = 0;  ///< active voxels of the lattice
  double bytes = 0;   ///< memory of the stage's data structures
  double planes = 0;  ///< distinct cut planes
  double pieces = 0;  ///< cuboids
  /// Point queries answered; when set, the benchmark reports queries_per_s.
  double queries = 0;
  /// Further counters reported as they are (e.g. "vertices").
  std::map<std::string, double> extra;
};

/// The body of one benchmark: runs the stage once on @a input at @a resolution, returns the time
/// of the stage alone (seconds; setup excluded) and fills @a counters.
using StageBody =
    std::function<double(const std::string& input, int resolution, Counters& counters)>;

/// Registers "<stage>/<impl>/<input>/<R>" for every input and resolution (or only those of
/// @a inputs / @a resolutions where given). A baseline body is not run where baselineRefusal()
/// objects (the benchmark reports the need instead).
void registerStage(const std::string& stage, const std::string& impl, bool isBaseline,
                   StageBody body, std::vector<std::string> inputs = {},
                   std::vector<int> resolutions = {});

/// Registers the benchmarks of every stage in input, resolution, stage order, so that the
/// artefacts prepared for one (input, R) serve all of its stages before they are freed.
void registerAll();

/// Benchmarks' main: registers, runs, reports.
int runMain(int argc, char** argv);

/// Distinct cut planes of a decomposition (paper mode: planes of concave edges).
std::size_t cutPlaneCount(const sweep::Decomposition& d);

/// @brief Midpoint subdivision: every triangle into four, the midpoint of each edge shared by
///        its two triangles and appended, at the same index, to every array of @a attributes
///        (for a pair: its model and its polycube points).
/// @return the new triangles (the old corner ids are kept)
std::vector<std::array<int, 3>> subdivideTriangles(
    const std::vector<std::array<int, 3>>& triangles,
    const std::vector<std::vector<Eigen::Vector3d>*>& attributes);

}  // namespace polyfab::bench
