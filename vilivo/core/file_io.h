// File helpers shared by every writer: atomic writes, so that an interrupted job never leaves a
// half-written file behind, and whole-file reads with errors that name the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace vilivo {

// Writes `content` to `path` atomically: a temporary file in the same folder, flushed, then
// renamed over `path`. Creates the parent folders. A `path` that is a device or FIFO (/dev/null,
// /dev/stdout) is written in place instead. Throws InputError naming the path on failure.
void writeFileAtomic(const std::string& path, const std::string& content);

// The whole content of a file. Throws InputError naming the path when it cannot be read.
std::string readFile(const std::string& path);

// A regular file's bytes mapped read-only (no copy into a buffer: what the frame reader decodes
// from); anything mmap cannot take (a pipe, an empty file) is read with readFile() instead.
// Throws InputError naming the path when it cannot be read. (This project's writers replace
// files by renaming, never truncate them in place, so a mapping stays whole.)
class FileBytes final {
 public:
  explicit FileBytes(const std::string& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }

 private:
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
  void* map_ = nullptr;  // the mapping, when mapped
  std::string copy_;     // the bytes, when read
};

}  // namespace vilivo
