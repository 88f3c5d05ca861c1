// File helpers shared by every writer: atomic writes, so that an interrupted job never leaves a
// half-written file behind, and whole-file reads with errors that name the file.
#pragma once

#include <string>

namespace vilivo {

// Writes `content` to `path` atomically: a temporary file in the same folder, flushed, then
// renamed over `path`. Creates the parent folders. A `path` that is a device or FIFO (/dev/null,
// /dev/stdout) is written in place instead. Throws InputError naming the path on failure.
void writeFileAtomic(const std::string& path, const std::string& content);

// The whole content of a file. Throws InputError naming the path when it cannot be read.
std::string readFile(const std::string& path);

}  // namespace vilivo
