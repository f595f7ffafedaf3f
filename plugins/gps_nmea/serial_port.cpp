#include "serial_port.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

namespace insd::gps_nmea {

std::optional<speed_t> baud_constant(int baud) {
  switch (baud) {
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return std::nullopt;
  }
}

bool SerialPort::open(const std::string& device, int baud, std::string& error) {
  close();
  const auto speed = baud_constant(baud);
  if (!speed) {
    error = "unsupported baud rate " + std::to_string(baud);
    return false;
  }
  // O_NOCTTY: a receiver must never become our controlling terminal (a hang-up would signal us).
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    error = device + ": " + std::strerror(errno);
    return false;
  }
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) {
    error = device + ": not a terminal: " + std::strerror(errno);
    close();
    return false;
  }
  cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, *speed);
  cfsetospeed(&tio, *speed);
  if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
    error = device + ": cannot configure: " + std::strerror(errno);
    close();
    return false;
  }
  tcflush(fd_, TCIFLUSH);  // bytes from before we configured the port are at the wrong settings
  return true;
}

bool SerialPort::set_baud(int baud, std::string& error) {
  const auto speed = baud_constant(baud);
  termios tio{};
  if (!speed || tcgetattr(fd_, &tio) != 0) {
    error = "cannot set baud rate " + std::to_string(baud);
    return false;
  }
  cfsetispeed(&tio, *speed);
  cfsetospeed(&tio, *speed);
  if (tcsetattr(fd_, TCSADRAIN, &tio) != 0) {
    error = std::string("cannot set baud rate: ") + std::strerror(errno);
    return false;
  }
  return true;
}

bool SerialPort::write_all(const std::string& bytes, std::string& error) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0) {
        error = "write timed out";
        return false;
      }
      continue;
    }
    error = std::string("write failed: ") + std::strerror(errno);
    return false;
  }
  tcdrain(fd_);
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace insd::gps_nmea
