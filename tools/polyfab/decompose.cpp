// polyfab decompose (in progress).
#include <iostream>

#include "commands.h"

namespace polyfab::cli {

Runner addDecomposeCommand(CLI::App& app) {
  (void)app;
  return [] {
    std::cerr << "polyfab: error: 'decompose' is not implemented yet\n";
    return 1;
  };
}

}  // namespace polyfab::cli
