#include "vilivo/core/path_policy.h"

#include <filesystem>
#include <system_error>

#include "vilivo/core/error.h"

namespace vilivo {

namespace fs = std::filesystem;

bool isSafePathComponent(const std::string& name) {
  if (name.empty() || name.size() > 128 || name[0] == '.' || name[0] == '-') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

void checkPathComponent(const std::string& name, const std::string& where, const std::string& field) {
  if (isSafePathComponent(name)) return;
  std::string shown;
  for (const char c : name) shown += (c >= 0x20 && c < 0x7f) ? c : '?';
  throw InputError(where, field,
                   "a name of 1-128 letters, digits and _.+- that does not start with '.' or '-' "
                   "(it becomes a file name)",
                   "'" + shown + "'");
}

bool isInsideFolder(const std::string& path, const std::string& folder) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) return false;
  const fs::path f = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  if (ec) return false;
  auto pi = p.begin();
  for (auto fi = f.begin(); fi != f.end(); ++fi, ++pi) {
    if (fi->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *fi) return false;
  }
  return true;
}

bool isSameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
  const fs::path pa = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path pb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return pa == pb;
}

}  // namespace vilivo
