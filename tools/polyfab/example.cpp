// polyfab example (in progress).
#include <iostream>

#include "commands.h"

namespace polyfab::cli {

Runner addExampleCommand(CLI::App& app) {
  (void)app;
  return [] {
    std::cerr << "polyfab: error: 'example' is not implemented yet\n";
    return 1;
  };
}

}  // namespace polyfab::cli
