// Errors of the ViLiVO libraries.
//
// Two kinds, as DESIGN.md asks:
//  - InputError: raised at a boundary (parsers, loaders, the command line) when a file or value
//    that a user supplied is wrong. It names the file (with a line where one is known), the field,
//    what was expected and, where useful, what was found.
//  - VILIVO_CHECK: an internal precondition of the core, which assumes valid input. A failure is
//    a bug in the caller, reported as std::logic_error with the source location.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace vilivo {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string expected, std::string found = {})
      : std::runtime_error(format(file, field, expected, found)),
        file_(std::move(file)),
        field_(std::move(field)),
        expected_(std::move(expected)),
        found_(std::move(found)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }

 private:
  static std::string format(const std::string& file, const std::string& field,
                            const std::string& expected, const std::string& found) {
    std::string msg = file.empty() ? std::string("<input>") : file;
    if (!field.empty()) msg += ": " + field;
    msg += ": expected " + expected;
    if (!found.empty()) msg += ", found " + found;
    return msg;
  }

  std::string file_, field_, expected_, found_;
};

namespace internal {
[[noreturn]] inline void checkFailed(const char* expr, const char* file, int line,
                                     const std::string& msg) {
  std::ostringstream os;
  os << file << ":" << line << ": check failed: " << expr;
  if (!msg.empty()) os << " (" << msg << ")";
  throw std::logic_error(os.str());
}
}  // namespace internal

}  // namespace vilivo

#define VILIVO_CHECK(cond)                                                  \
  do {                                                                      \
    if (!(cond)) ::vilivo::internal::checkFailed(#cond, __FILE__, __LINE__, {}); \
  } while (false)

#define VILIVO_CHECK_MSG(cond, msg)                                           \
  do {                                                                        \
    if (!(cond)) {                                                            \
      std::ostringstream vilivo_check_os_;                                    \
      vilivo_check_os_ << msg;                                                \
      ::vilivo::internal::checkFailed(#cond, __FILE__, __LINE__, vilivo_check_os_.str()); \
    }                                                                         \
  } while (false)
