#pragma once
// The command-line front of a device emulator on a pseudo-terminal (lineup_ptu_emulator,
// lineup_rwi_emulator): fault-injection options, print the device path, serve until SIGINT or
// SIGTERM. Header-only; the tool links CLI11.
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

namespace lineup::hal::serial {

namespace detail {
inline volatile std::sig_atomic_t g_emulator_stop = 0;
inline void on_emulator_signal(int) { g_emulator_stop = 1; }
}  // namespace detail

// Emulator: constructible from Options (with a `seed`), set_drop_rate, set_corrupt_rate, path().
// set_delay(emulator, delay) applies --delay-ms (each device names its delay differently).
template <class Emulator, class Options, class SetDelay>
int run_emulator_tool(int argc, char** argv, const char* title, const char* delay_help, SetDelay set_delay) {
  CLI::App app{title};
  double drop = 0, corrupt = 0;
  int delay_ms = 0;
  std::uint32_t seed = 1;
  app.add_option("--drop", drop, "probability that an output byte is lost")->check(CLI::Range(0.0, 1.0));
  app.add_option("--corrupt", corrupt, "probability that an output byte is corrupted")->check(CLI::Range(0.0, 1.0));
  app.add_option("--delay-ms", delay_ms, delay_help)->check(CLI::Range(0, 60000));
  app.add_option("--seed", seed, "random seed of the fault injection");
  CLI11_PARSE(app, argc, argv);
  Options o;
  o.seed = seed;
  Emulator emu(o);
  emu.set_drop_rate(drop);
  emu.set_corrupt_rate(corrupt);
  set_delay(emu, std::chrono::milliseconds(delay_ms));
  std::signal(SIGINT, detail::on_emulator_signal);
  std::signal(SIGTERM, detail::on_emulator_signal);
  std::printf("%s\n", emu.path().c_str());
  std::fflush(stdout);
  // The emulator serves on its own thread; this one only waits for the signal.
  while (detail::g_emulator_stop == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return 0;
}

}  // namespace lineup::hal::serial
