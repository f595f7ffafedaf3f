#include "fake_i2c_dev.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <span>
#include <stdexcept>

namespace insd::test {
namespace {

FakeI2cDev* g_active = nullptr;

int fail(int e) {
  errno = e;
  return -1;
}

int errno_of(I2cError e) {
  switch (e) {
    case I2cError::kOk: return 0;
    case I2cError::kNack: return ENXIO;  // what i2c-dev gives for an unacknowledged address
    case I2cError::kTimeout: return ETIMEDOUT;
    case I2cError::kBadArgument: return EINVAL;
    case I2cError::kIo: break;
  }
  return EIO;
}

}  // namespace

FakeI2cDev::FakeI2cDev(SimI2cBus& bus) : bus_(bus) {
  if (g_active != nullptr) throw std::logic_error("one FakeI2cDev at a time");
  path_ = (std::filesystem::temp_directory_path() / ("insd-fake-i2c-" + std::to_string(::getpid()))).string();
  const int fd = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot create " + path_);
  struct stat st {};
  ::fstat(fd, &st);
  ::close(fd);
  dev_ = st.st_dev;
  ino_ = st.st_ino;
  g_active = this;
}

FakeI2cDev::~FakeI2cDev() {
  g_active = nullptr;
  std::remove(path_.c_str());
}

bool FakeI2cDev::serve(int fd, unsigned long request, void* arg, int& result) {
  if (g_active == nullptr) return false;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_dev != g_active->dev_ || st.st_ino != g_active->ino_) return false;
  result = g_active->handle(request, arg);
  return true;
}

int FakeI2cDev::handle(unsigned long request, void* arg) {
  FakeIoctl call{.request = request, .msgs = {}, .result = 0};
  if (request == I2C_RDWR && arg != nullptr) {
    const auto& data = *static_cast<const i2c_rdwr_ioctl_data*>(arg);
    if (data.msgs != nullptr) call.msgs.assign(data.msgs, data.msgs + std::min<__u32>(data.nmsgs, I2C_RDWR_IOCTL_MAX_MSGS));
  }
  const int saved = errno;
  int result = request == I2C_RDWR ? (arg == nullptr ? fail(EFAULT) : rdwr(*static_cast<const i2c_rdwr_ioctl_data*>(arg)))
                                   : fail(ENOTTY);  // not a request the rdwr mode may use
  call.result = result;
  const int e = errno;
  calls_.push_back(std::move(call));
  errno = result < 0 ? e : saved;
  return result;
}

int FakeI2cDev::rdwr(const i2c_rdwr_ioctl_data& data) {
  // The checks drivers/i2c/i2c-dev.c makes before a transfer.
  if (data.msgs == nullptr || data.nmsgs == 0 || data.nmsgs > I2C_RDWR_IOCTL_MAX_MSGS) return fail(EINVAL);
  const std::span<const i2c_msg> msgs(data.msgs, data.nmsgs);
  for (const i2c_msg& m : msgs) {
    if (m.len > 8192 || (m.len > 0 && m.buf == nullptr)) return fail(EINVAL);
    if (m.flags & I2C_M_TEN) return fail(EINVAL);  // the chips have 7-bit addresses
  }
  if (fail_next_errno != 0) {
    const int e = fail_next_errno;
    fail_next_errno = 0;
    return fail(e);
  }
  I2cError e = I2cError::kOk;
  const bool register_read = msgs.size() == 2 && !(msgs[0].flags & I2C_M_RD) && msgs[0].len == 1 &&
                             (msgs[1].flags & I2C_M_RD) && msgs[1].addr == msgs[0].addr && msgs[1].len > 0;
  const bool register_write = msgs.size() == 1 && !(msgs[0].flags & I2C_M_RD) && msgs[0].len == 2;
  if (register_read) {
    e = bus_.read_block(static_cast<std::uint8_t>(msgs[0].addr), msgs[0].buf[0],
                        std::span<std::uint8_t>(msgs[1].buf, msgs[1].len));
  } else if (register_write) {
    e = bus_.write_byte(static_cast<std::uint8_t>(msgs[0].addr), msgs[0].buf[0], msgs[0].buf[1]);
  } else {
    return fail(EOPNOTSUPP);  // a message shape no register-map chip answers
  }
  if (e != I2cError::kOk) return fail(errno_of(e));
  return static_cast<int>(msgs.size());  // i2c-dev returns the number of messages transferred
}

}  // namespace insd::test

// The process's ioctl(): the fake node's requests are served above, the rest reach the kernel.
extern "C" int ioctl(int fd, unsigned long request, ...) __THROW {
  va_list args;
  va_start(args, request);
  void* arg = va_arg(args, void*);
  va_end(args);
  int result = 0;
  if (insd::test::FakeI2cDev::serve(fd, request, arg, result)) return result;
  return static_cast<int>(::syscall(SYS_ioctl, fd, request, arg));
}
