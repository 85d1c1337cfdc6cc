// polyfab: decompose a model into fabricable pieces through its polycube map.
#include <polyfab/io/error.h>

#include <cstring>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <map>
#include <string>
#include <utility>

#include "commands.h"

namespace {

/// Library messages name option fields (lattice.resolution); the CLI's user knows the flags.
std::string cliMessage(std::string message) {
  static const std::pair<const char*, const char*> fields[] = {
      {"lattice.resolution", "--resolution"},
      {"lattice.scale", "--scale"},
      {"lattice.snapTolerance", "--snap-tolerance"},
      {"lattice.alignTolerance", "--align-tolerance"},
      {"mapping.quadSize", "--quad-size"},
      {"sweep.mode", "--cuts"},
      {"options.threads", "--threads"},
      {"options.until", "--until"}};
  for (const auto& [field, flag] : fields)
    for (std::size_t at = message.find(field); at != std::string::npos;
         at = message.find(field, at + std::strlen(flag)))
      message.replace(at, std::strlen(field), flag);
  return message;
}

/// One run is one large job: keep freed memory in the process for the next allocation. By
/// default glibc unmaps every block over 32 MiB when it is freed (and trims the heap), and the
/// kernel zeroes each page again on first touch of the next one; on a 3.57 M-triangle pair
/// that halves the page faults (690 k -> 360 k, mostly vectors of a few million elements
/// made and dropped stage after stage) for a few percent more peak memory.
void keepFreedMemory() {
#if defined(__GLIBC__)
  constexpr int kLarge = 1 << 30;
  mallopt(M_MMAP_THRESHOLD, kLarge);
  mallopt(M_TRIM_THRESHOLD, kLarge);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keepFreedMemory();
  CLI::App app{
      "polyfab: split a 3D model into pieces that are easier to fabricate, through its "
      "polycube map"};
  app.set_version_flag("--version", std::string("polyfab ") + POLYFAB_VERSION);
  app.require_subcommand(1);
  std::map<CLI::App*, polyfab::cli::Runner> runners;
  auto add = [&](const char* name, const char* help, auto adder) {
    CLI::App* sub = app.add_subcommand(name, help);
    runners[sub] = adder(*sub);
  };
  add("info", "Read, validate and snap a model/polycube pair and report on it",
      polyfab::cli::addInfoCommand);
  add("example", "Write one of polyfab's synthetic model/polycube pairs",
      polyfab::cli::addExampleCommand);
  add("decompose", "Cut the polycube into cuboids and map them onto the model",
      polyfab::cli::addDecomposeCommand);
  add("render", "Draw a decomposition (an output folder of decompose) as a PNG picture",
      polyfab::cli::addRenderCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const polyfab::Error& e) {
    std::cerr << "polyfab: error: " << cliMessage(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "polyfab: error: out of memory (try a lower --resolution)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "polyfab: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
