#pragma once
// Shared by the libFuzzer targets: the readers take paths, so each input is written to one
// per-process temporary file first. Bad input must end in sss::InputError (a clean, one-line
// error); anything else escaping — another exception, a crash, a sanitizer report — is a bug.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace sss::fuzz {

inline const std::string& InputPath(const char* extension) {
  static const std::string path = "/tmp/sss-fuzz-" + std::to_string(getpid()) + extension;
  return path;
}

inline void WriteInput(const std::string& path, const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
}

}  // namespace sss::fuzz
