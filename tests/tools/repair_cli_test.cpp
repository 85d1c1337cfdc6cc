// Pairs with the defects of real polycube tools (issue 11) decompose end to end with closed
// pieces, and `polyfab info` / report.json list what was repaired.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_common.h"

namespace polyfab::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Case {
  const char* name;
  std::size_t pieces;
  std::vector<const char*> warnings;  // each must appear in info's output and in report.json
};

const Case kCases[] = {
    {"folded",
     11,
     {"2 boundary faces of 100 disagreed with their element's orientation",
      "the model has 6 folded or inverted and 0 flat (zero-volume) of 114 elements",
      "the polycube has 6 inverted and 0 flat (zero-volume) of 114 elements"}},
    {"inverted", 11, {"the polycube has 6 inverted and 0 flat (zero-volume) of 114 elements"}},
    {"trailing",
     11,
     {"trailing_model.vtk:290: ignored the text after the complete dataset ('*** An error",
      "trailing_polycube.vtk:290: ignored the text after the complete dataset"}},
    {"touching",
     2,
     {"solids touch along 1 edge or at vertices: split 2 vertices (first: vertex 4)"}},
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class RepairedPairs : public ::testing::TestWithParam<Case> {};

TEST_P(RepairedPairs, DecomposeWithClosedPiecesAndTheirWarnings) {
  const Case& c = GetParam();
  const std::string model = testData(std::string("repair/") + c.name + "_model.vtk").string();
  const std::string polycube = testData(std::string("repair/") + c.name + "_polycube.vtk").string();

  const CliResult info = runCli({"info", model, polycube});
  ASSERT_EQ(info.exitCode, 0) << info.err;
  for (const char* w : c.warnings) {
    const std::size_t at = info.out.find(w);
    ASSERT_NE(at, std::string::npos) << w << "\n" << info.out;
    EXPECT_EQ(info.out.rfind("\nwarning     ", at), info.out.rfind('\n', at)) << w;  // its line
  }

  TempDir out;
  const fs::path dir = out / "pieces";
  const CliResult run = runCli({"decompose", model, polycube, "-o", dir.string(), "-q"});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const json report = json::parse(readText(dir / "report.json"));
  EXPECT_EQ(report["counts"]["pieces"].get<std::size_t>(), c.pieces);
  EXPECT_EQ(report["totals"]["balls"].get<std::size_t>(), c.pieces);  // closed, manifold, balls
  EXPECT_LT(std::abs(report["totals"]["volume_error"].get<double>()), 1e-9);
  const std::string warnings = report["warnings"].dump();
  for (const char* w : c.warnings) EXPECT_NE(warnings.find(w), std::string::npos) << w;
  // The pieces are exact (no lattice fallback): elements snapping turned over were turned back.
  const json& totals = report["totals"];
  EXPECT_EQ(totals["skin"], "exact") << warnings;
  EXPECT_EQ(totals["exact"]["turned_after_untangling"].get<std::size_t>(), 0u);
  if (std::string(c.name) == "folded" || std::string(c.name) == "inverted") {
    EXPECT_GT(totals["exact"]["turned_elements"].get<std::size_t>(), 0u);
    EXPECT_GT(totals["exact"]["untangled_vertices"].get<std::size_t>(), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Issue11, RepairedPairs, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace polyfab::test
