#include "sss/io/gdal_util.h"

#include <cpl_error.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <mutex>

namespace sss::io {

void RegisterGdalOnce() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

ScopedGdalErrors::ScopedGdalErrors() {
  CPLErrorReset();
  CPLPushErrorHandlerEx(&ScopedGdalErrors::Handle, this);
}

ScopedGdalErrors::~ScopedGdalErrors() { CPLPopErrorHandler(); }

std::string ScopedGdalErrors::Describe(const std::string& what) const {
  return messages_.empty() ? what : fmt::format("{} ({})", what, fmt::join(messages_, "; "));
}

void CPL_STDCALL ScopedGdalErrors::Handle(CPLErr level, CPLErrorNum, const char* message) {
  auto* self = static_cast<ScopedGdalErrors*>(CPLGetErrorHandlerUserData());
  if (self != nullptr && level >= CE_Failure && message != nullptr) {
    self->messages_.emplace_back(message);
  }
}

}  // namespace sss::io
