#include "sss/core/error.h"

namespace sss {
namespace {

std::string Compose(const std::string& file, const std::string& where, const std::string& what) {
  std::string message;
  if (!file.empty()) message += file;
  if (!where.empty()) message += (message.empty() ? "" : ": ") + where;
  if (!message.empty()) message += ": ";
  return message + what;
}

}  // namespace

InputError::InputError(const std::string& file, const std::string& where, const std::string& what)
    : std::runtime_error(Compose(file, where, what)), file_(file), where_(where) {}

}  // namespace sss
