// lineup_rwi_emulator: an RWI base controller on a pseudo-terminal, for running the base driver
// without the base. Prints the device path, then serves until SIGINT/SIGTERM.
//   lineup_rwi_emulator [--drop P] [--corrupt P] [--delay-ms N] [--seed N]
#include "lineup/hal/rwi/emulator.hpp"
#include "lineup/hal/serial/emulator_tool.hpp"

int main(int argc, char** argv) {
  namespace rwi = lineup::hal::rwi;
  return lineup::hal::serial::run_emulator_tool<rwi::Emulator, rwi::EmulatorOptions>(
      argc, argv, "RWI base controller emulator (binary direct mode) on a pseudo-terminal",
      "delay of all output, ms", [](rwi::Emulator& e, std::chrono::milliseconds d) { e.set_output_delay(d); });
}
