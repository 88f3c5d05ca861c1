#include "vilivo/core/file_io.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vilivo/core/error.h"

namespace vilivo {

namespace fs = std::filesystem;

namespace {

// Writes in place, for targets that a rename must not replace.
void writeInPlace(const std::string& path, const std::string& content) {
  std::ofstream f(path, std::ios::binary);
  f << content;
  if (!f.flush()) throw InputError(path, "", "a writable output", std::strerror(errno));
}

}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  std::error_code ec;
  // A device or FIFO (/dev/null, /dev/stdout, a pipe) is written to, never renamed over: the
  // rename would put a regular file in its place.
  const fs::file_status st = fs::status(target, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
    if (fs::is_directory(st)) throw InputError(path, "", "a file path", "a directory");
    writeInPlace(path, content);
    return;
  }
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." +
                          std::to_string(counter.fetch_add(1));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path, "", "a writable location", std::strerror(errno));
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError(path, "", "a complete write", why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError(path, "", "a complete write", why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError(path, "", "a file that can be replaced", why);
  }
}

std::string readFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "an existing file", "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path, "", "a file", "a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "a readable file", std::strerror(errno));
  // A regular file in one read of its size; anything else (a pipe) through the stream buffer.
  const auto size = fs::is_regular_file(path, ec) ? fs::file_size(path, ec) : static_cast<uintmax_t>(-1);
  if (!ec && size != static_cast<uintmax_t>(-1)) {
    std::string bytes(static_cast<size_t>(size), '\0');
    if (in.read(bytes.data(), static_cast<std::streamsize>(size)) && in.peek() == std::char_traits<char>::eof())
      return bytes;
    in.clear();
    in.seekg(0);
  }
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

FileBytes::FileBytes(const std::string& path) {
  // Only a regular file is opened here (a FIFO must be opened once, by readFile()).
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* m = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (m != MAP_FAILED) {
        map_ = m;
        data_ = static_cast<const uint8_t*>(m);
        size_ = static_cast<size_t>(st.st_size);
      }
    }
    if (fd >= 0) ::close(fd);
  }
  if (map_) return;
  copy_ = readFile(path);  // errors name the path
  data_ = reinterpret_cast<const uint8_t*>(copy_.data());
  size_ = copy_.size();
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, size_);
}

}  // namespace vilivo
