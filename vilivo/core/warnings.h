// Warnings for the user: a value taken with a correction (a lens's field of view clamped, a
// calibration fitted with a residual above its bound). The libraries report them here; the
// command line prints each on stderr as "warning: ..." once per run, however often a file is read.
#pragma once

#include <functional>
#include <string>

namespace vilivo {

// Reports a warning to the sink (by default stderr, each distinct message once).
void warn(const std::string& message);

// Replaces the sink (tests capture warnings); an empty function restores the default. Returns
// the previous sink.
std::function<void(const std::string&)> setWarningSink(std::function<void(const std::string&)> sink);

}  // namespace vilivo
