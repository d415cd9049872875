// lineup_ptu_emulator: a Directed Perception pan-tilt unit on a pseudo-terminal, for running the
// head driver without the head. Prints the device path, then serves until SIGINT/SIGTERM.
//   lineup_ptu_emulator [--drop P] [--corrupt P] [--delay-ms N] [--seed N]
#include "lineup/hal/ptu/emulator.hpp"
#include "lineup/hal/serial/emulator_tool.hpp"

int main(int argc, char** argv) {
  namespace ptu = lineup::hal::ptu;
  return lineup::hal::serial::run_emulator_tool<ptu::Emulator, ptu::EmulatorOptions>(
      argc, argv, "Directed Perception PTU emulator on a pseudo-terminal", "delay of every reply, ms",
      [](ptu::Emulator& e, std::chrono::milliseconds d) { e.set_reply_delay(d); });
}
