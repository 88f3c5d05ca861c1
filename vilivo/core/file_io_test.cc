#include "vilivo/core/file_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "vilivo/core/error.h"

namespace vilivo {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("vilivo_file_io_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(FileIoTest, AtomicWriteCreatesFoldersAndLeavesNoTemporaries) {
  const fs::path d = tempDir();
  const std::string path = (d / "a" / "b" / "out.txt").string();
  writeFileAtomic(path, "first");
  writeFileAtomic(path, "second");
  EXPECT_EQ(readFile(path), "second");
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(d / "a" / "b")) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  fs::remove_all(d);
}

TEST(FileIoTest, DevicesAndFifosAreWrittenNotReplaced) {
  writeFileAtomic("/dev/null", "discarded");
  struct stat st;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  const fs::path d = tempDir();
  const std::string fifo = (d / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A reader in another process, so that opening the FIFO for writing does not block.
  const pid_t pid = ::fork();
  if (pid == 0) {
    FILE* f = std::fopen(fifo.c_str(), "r");
    char buf[64] = {0};
    const size_t n = f ? std::fread(buf, 1, sizeof buf - 1, f) : 0;
    ::_exit(n == 5 && std::string(buf) == "hello" ? 0 : 1);
  }
  writeFileAtomic(fifo, "hello");
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  fs::remove_all(d);
}

TEST(FileIoTest, ErrorsNameThePath) {
  try {
    readFile("/no/such/file");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/no/such/file");
  }
  EXPECT_THROW(writeFileAtomic("/proc/definitely/not/writable", "x"), InputError);
  const fs::path d = tempDir();
  EXPECT_THROW(writeFileAtomic(d.string(), "x"), InputError);  // a directory
  fs::remove_all(d);
}

// Mapped or read, the same bytes; an empty file and a FIFO are read; errors name the path.
TEST(FileIoTest, FileBytesMapsRegularFilesAndReadsTheRest) {
  const fs::path d = tempDir();
  std::string content(100000, '\0');
  for (size_t i = 0; i < content.size(); ++i) content[i] = static_cast<char>(i * 7 + 3);
  writeFileAtomic((d / "a.bin").string(), content);
  {
    const FileBytes bytes((d / "a.bin").string());
    ASSERT_EQ(bytes.size(), content.size());
    EXPECT_EQ(std::memcmp(bytes.data(), content.data(), content.size()), 0);
  }
  writeFileAtomic((d / "empty").string(), "");
  EXPECT_EQ(FileBytes((d / "empty").string()).size(), 0u);
  const fs::path fifo = d / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    FILE* f = std::fopen(fifo.c_str(), "w");
    std::fputs("through a pipe", f);
    std::fclose(f);
    ::_exit(0);
  }
  {
    const FileBytes piped(fifo.string());
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(piped.data()), piped.size()), "through a pipe");
  }
  ::waitpid(child, nullptr, 0);
  try {
    FileBytes missing((d / "missing").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (d / "missing").string());
  }
  fs::remove_all(d);
}

}  // namespace
}  // namespace vilivo
