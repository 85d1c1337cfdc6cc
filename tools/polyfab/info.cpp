// polyfab info (in progress).
#include <iostream>

#include "commands.h"

namespace polyfab::cli {

Runner addInfoCommand(CLI::App& app) {
  (void)app;
  return [] {
    std::cerr << "polyfab: error: 'info' is not implemented yet\n";
    return 1;
  };
}

}  // namespace polyfab::cli
