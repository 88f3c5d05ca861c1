#include "vilivo/core/warnings.h"

#include <cstdio>
#include <mutex>
#include <set>

namespace vilivo {

namespace {

std::mutex g_mutex;
std::function<void(const std::string&)> g_sink;

void printOnce(const std::string& message) {
  static std::set<std::string> printed;
  if (printed.insert(message).second) std::fprintf(stderr, "warning: %s\n", message.c_str());
}

}  // namespace

void warn(const std::string& message) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_sink)
    g_sink(message);
  else
    printOnce(message);
}

std::function<void(const std::string&)> setWarningSink(std::function<void(const std::string&)> sink) {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::function<void(const std::string&)> previous = std::move(g_sink);
  g_sink = std::move(sink);
  return previous;
}

}  // namespace vilivo
