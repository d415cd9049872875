#pragma once
// The errand's commands of the `lineup` tool:
//   lineup order ITEM [--phrase TEXT] [--return-to PLACE] [--places FILE] [--wait]
//   lineup errand status [--follow]
//   lineup errand cancel [--order ID]
// Each subcommand runs from its CLI11 callback and ends the parse with its exit code.
#include <string>

namespace CLI {
class App;
}

namespace lineup::cli {

// Where main() keeps the global DDS options; read when a command runs (after parsing).
struct DdsOptions {
  const int* domain = nullptr;  // < 0: $LINEUP_DOMAIN or 0
  const std::string* profile = nullptr;
  const std::string* profiles_file = nullptr;
};

void add_errand_commands(CLI::App& app, DdsOptions dds);

}  // namespace lineup::cli
