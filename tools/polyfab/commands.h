#pragma once
// Subcommands of the polyfab CLI. Each registers its options on a CLI11 subcommand and returns
// the function that runs it (exit code 0 done, 1 input or processing error).

#include <CLI/CLI.hpp>
#include <functional>

namespace polyfab::cli {

using Runner = std::function<int()>;

Runner addInfoCommand(CLI::App& app);
Runner addExampleCommand(CLI::App& app);
Runner addDecomposeCommand(CLI::App& app);
Runner addRenderCommand(CLI::App& app);

}  // namespace polyfab::cli
