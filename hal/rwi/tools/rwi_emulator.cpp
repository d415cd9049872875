// lineup_rwi_emulator: an RWI base controller on a pseudo-terminal, for running the base driver
// without the base. Prints the device path, then serves until SIGINT/SIGTERM.
//   lineup_rwi_emulator [--drop P] [--corrupt P] [--delay-ms N] [--seed N]
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "lineup/hal/rwi/emulator.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"RWI base controller emulator (binary direct mode) on a pseudo-terminal"};
  double drop = 0, corrupt = 0;
  int delay_ms = 0;
  std::uint32_t seed = 1;
  app.add_option("--drop", drop, "probability that an output byte is lost")->check(CLI::Range(0.0, 1.0));
  app.add_option("--corrupt", corrupt, "probability that an output byte is corrupted")->check(CLI::Range(0.0, 1.0));
  app.add_option("--delay-ms", delay_ms, "delay of all output, ms")->check(CLI::Range(0, 60000));
  app.add_option("--seed", seed, "random seed of the fault injection");
  CLI11_PARSE(app, argc, argv);
  lineup::hal::rwi::EmulatorOptions o;
  o.seed = seed;
  lineup::hal::rwi::Emulator emu(o);
  emu.set_drop_rate(drop);
  emu.set_corrupt_rate(corrupt);
  emu.set_output_delay(std::chrono::milliseconds(delay_ms));
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::printf("%s\n", emu.path().c_str());
  std::fflush(stdout);
  while (g_stop == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return 0;
}
