// A serial port for an NMEA receiver: raw 8N1, no flow control, non-blocking (termios).
#pragma once

#include <optional>
#include <string>

#include <termios.h>

namespace insd::gps_nmea {

// The termios constant of a baud rate, or nullopt if Linux has none.
std::optional<speed_t> baud_constant(int baud);

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort() { close(); }

  // Opens `device` at `baud`: raw (no echo, no line discipline, no CR/LF translation), 8 data
  // bits, no parity, 1 stop bit, no hardware or software flow control, receiver on, modem control
  // lines ignored, O_NONBLOCK. On failure returns false with a message in `error`.
  bool open(const std::string& device, int baud, std::string& error);
  // Changes the rate of an open port (after telling the receiver to switch).
  bool set_baud(int baud, std::string& error);
  // Writes all of `bytes` (waiting for the port to drain); false on error.
  bool write_all(const std::string& bytes, std::string& error);
  void close();
  int fd() const { return fd_; }
  bool is_open() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace insd::gps_nmea
