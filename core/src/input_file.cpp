// read_input_file: a regular file of bounded size, checked on the open descriptor.
#include "throwkit/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "throwkit/error.hpp"

namespace throwkit {

namespace {
// Closes the descriptor on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}
}  // namespace

std::string format_bytes(std::uintmax_t b) {
  if (b >= (1u << 20) && b % (1u << 20) == 0) return std::to_string(b >> 20) + " MiB";
  if (b >= 1024 && b % 1024 == 0) return std::to_string(b >> 10) + " KiB";
  return std::to_string(b) + " bytes";
}

std::string quote_for_message(std::string_view s, std::size_t max_chars) {
  if (s.size() <= max_chars) return "'" + std::string(s) + "'";
  return "'" + std::string(s.substr(0, max_chars)) + "'... (" + std::to_string(s.size()) + " characters)";
}

std::string read_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  const std::string who = what + " " + path;
  Fd f;
  // O_NONBLOCK: opening a FIFO for reading does not wait for a writer
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (f.fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw Error(who + ": file not found (check the path)");
    throw Error(who + ": cannot open for reading: " + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw Error(who + ": cannot stat: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw Error(who + ": is " + kind_of(st.st_mode) + ", not a regular file (give the path of a " + what + " file)");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw Error(who + ": " + std::to_string(st.st_size) + " bytes, more than the " + format_bytes(max_bytes) +
                " a " + what + " file may have");
  // back to blocking reads for a regular file (O_NONBLOCK has no effect on them, but be plain)
  ::fcntl(f.fd, F_SETFL, ::fcntl(f.fd, F_GETFL) & ~O_NONBLOCK);
  std::string out;
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  for (;;) {
    if (got == out.size()) {
      if (out.size() > max_bytes) break;
      out.resize(std::min<std::uintmax_t>(max_bytes + 1, std::max<std::size_t>(2 * out.size(), 4096)));
    }
    const ssize_t n = ::read(f.fd, out.data() + got, out.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(who + ": read error: " + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > max_bytes)
    throw Error(who + ": grew past the " + format_bytes(max_bytes) + " a " + what + " file may have while being read");
  out.resize(got);
  return out;
}

}  // namespace throwkit
