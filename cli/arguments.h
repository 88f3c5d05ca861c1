// Argument forms that several subcommands share.
#pragma once

#include <cstddef>
#include <string>

namespace vilivo::cli {

// "A:B" (B exclusive; either side may be empty) into [first, end); `end` keeps its value when B
// is empty. Throws InputError naming --frames.
void parseFrames(const std::string& s, size_t* first, size_t* end);

// "WxH" into width and height; an empty string leaves them as they are. Throws InputError naming
// --resolution.
void parseResolution(const std::string& s, int* width, int* height);

}  // namespace vilivo::cli
