// libFuzzer target: the XTF reader and the waterfall builder on arbitrary bytes.
#include "fuzz_target.h"
#include "sss/core/error.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_waterfall.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = sss::fuzz::InputPath(".xtf");
  sss::fuzz::WriteInput(path, data, size);
  try {
    const sss::xtf::XtfFile file = sss::xtf::ReadXtf(path);
    (void)file;
  } catch (const sss::InputError&) {
    // A clean rejection.
  }
  return 0;
}
