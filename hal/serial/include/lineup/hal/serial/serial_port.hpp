#pragma once
// serial::Port: a POSIX serial line (termios, raw 8N1, no flow control) with timed reads and
// writes and reopening. Used from one device I/O thread; the calls may block up to their
// timeout, so never call them on a component's executor.
//
// serial::PseudoTerminal: a pty pair (posix_openpt) for device emulators: the emulator owns the
// master side, the backend under test opens slave_path() as if it were the device.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace lineup::hal::serial {

using Millis = std::chrono::milliseconds;

class Port {
 public:
  Port() = default;
  ~Port();
  Port(const Port&) = delete;
  Port& operator=(const Port&) = delete;

  // Opens `path` at `baud` (9600, 19200, 38400, 57600, 115200), raw 8N1, no flow control.
  // Returns false with error() set; closes a port already open first.
  bool open(const std::string& path, int baud);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }

  // Reads what is available, waiting up to `timeout` for the first byte. Returns the number of
  // bytes read, 0 on timeout, -1 on an error (error() set; the port should be reopened).
  // When `wake_fd` >= 0 (an eventfd) becomes readable the wait ends early with 0.
  long read_some(std::uint8_t* buf, std::size_t n, Millis timeout, int wake_fd = -1);
  // Writes all bytes within `timeout`. False (error() set) on error or timeout.
  bool write_all(const std::uint8_t* data, std::size_t n, Millis timeout);
  bool write_all(std::string_view text, Millis timeout) {
    return write_all(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), timeout);
  }
  // Discards unread input.
  void flush_input();

 private:
  int fd_ = -1;
  std::string path_;
  std::string error_;
};

// The termios speed constant for a baud rate, or 0 when unsupported.
unsigned baud_constant(int baud);

class PseudoTerminal {
 public:
  // Creates the pair; throws std::runtime_error when the system refuses. The slave side is set
  // raw (no echo, no line editing) and kept open by the emulator, so that the backend can
  // close and reopen it without the master seeing a hang-up.
  PseudoTerminal();
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  int master_fd() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }

 private:
  int master_ = -1;
  int slave_keepalive_ = -1;
  std::string slave_path_;
};

}  // namespace lineup::hal::serial
