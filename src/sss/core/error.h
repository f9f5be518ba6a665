#pragma once
// Errors by kind (see STYLE.md): bad user input is an InputError that names the file, the
// record or line, and what was expected; it is caught once in main and printed as one line.

#include <stdexcept>
#include <string>

namespace sss {

class InputError : public std::runtime_error {
 public:
  // `file`: the offending file (may be empty); `where`: record, line or key (may be empty);
  // `what`: what was wrong and what was expected.
  InputError(const std::string& file, const std::string& where, const std::string& what);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  std::string file_;
  std::string where_;
};

}  // namespace sss
