#include "lineup/hal/serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace lineup::hal::serial {

namespace {

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

void make_raw(termios& t) {
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
}

}  // namespace

unsigned baud_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return 0;
  }
}

Port::~Port() { close(); }

bool Port::open(const std::string& path, int baud) {
  close();
  path_ = path;
  const unsigned speed = baud_constant(baud);
  if (speed == 0) {
    error_ = path + ": unsupported baud rate " + std::to_string(baud);
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error_ = errno_text(("open " + path).c_str());
    return false;
  }
  termios t{};
  if (tcgetattr(fd, &t) != 0) {
    error_ = errno_text(("tcgetattr " + path).c_str());
    ::close(fd);
    return false;
  }
  make_raw(t);
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0) {
    error_ = errno_text(("tcsetattr " + path).c_str());
    ::close(fd);
    return false;
  }
  tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  error_.clear();
  return true;
}

void Port::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

long Port::read_some(std::uint8_t* buf, std::size_t n, Millis timeout, int wake_fd) {
  if (fd_ < 0) {
    error_ = "port not open";
    return -1;
  }
  pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_fd, POLLIN, 0}};
  const int nfds = wake_fd >= 0 ? 2 : 1;
  const int r = ::poll(fds, nfds, static_cast<int>(timeout.count()));
  if (r < 0) {
    if (errno == EINTR) return 0;
    error_ = errno_text("poll");
    return -1;
  }
  if (r == 0 || (fds[0].revents & (POLLIN | POLLERR | POLLHUP)) == 0) return 0;
  const ssize_t got = ::read(fd_, buf, n);
  if (got < 0) {
    if (errno == EAGAIN || errno == EINTR) return 0;
    error_ = errno_text(("read " + path_).c_str());
    return -1;
  }
  if (got == 0 && (fds[0].revents & POLLHUP) != 0) {
    error_ = path_ + ": hang-up";
    return -1;
  }
  return got;
}

bool Port::write_all(const std::uint8_t* data, std::size_t n, Millis timeout) {
  if (fd_ < 0) {
    error_ = "port not open";
    return false;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) {
      error_ = errno_text(("write " + path_).c_str());
      return false;
    }
    const auto left = std::chrono::duration_cast<Millis>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      error_ = path_ + ": write timed out";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left.count()));
  }
  return true;
}

void Port::flush_input() {
  if (fd_ < 0) return;
  tcflush(fd_, TCIFLUSH);
  std::uint8_t junk[256];
  while (::read(fd_, junk, sizeof junk) > 0) {
  }
}

PseudoTerminal::PseudoTerminal() {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) throw std::runtime_error(errno_text("posix_openpt"));
  if (grantpt(master_) != 0 || unlockpt(master_) != 0) {
    const auto e = errno_text("grantpt/unlockpt");
    ::close(master_);
    throw std::runtime_error(e);
  }
  char name[128];
  if (ptsname_r(master_, name, sizeof name) != 0) {
    const auto e = errno_text("ptsname_r");
    ::close(master_);
    throw std::runtime_error(e);
  }
  slave_path_ = name;
  slave_keepalive_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_keepalive_ < 0) {
    const auto e = errno_text(("open " + slave_path_).c_str());
    ::close(master_);
    throw std::runtime_error(e);
  }
  termios t{};
  tcgetattr(slave_keepalive_, &t);
  make_raw(t);
  tcsetattr(slave_keepalive_, TCSANOW, &t);
  const int flags = fcntl(master_, F_GETFL);
  fcntl(master_, F_SETFL, flags | O_NONBLOCK);
}

PseudoTerminal::~PseudoTerminal() {
  if (slave_keepalive_ >= 0) ::close(slave_keepalive_);
  if (master_ >= 0) ::close(master_);
}

}  // namespace lineup::hal::serial
