// libFuzzer target: the JSF reader and its conversion to XTF structures on arbitrary bytes.
#include "fuzz_target.h"
#include "sss/core/error.h"
#include "sss/jsf/jsf_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = sss::fuzz::InputPath(".jsf");
  sss::fuzz::WriteInput(path, data, size);
  try {
    const sss::jsf::JsfFile file = sss::jsf::ReadJsf(path);
    const sss::xtf::XtfFile as_xtf = sss::jsf::JsfAsXtf(file);
    (void)as_xtf;
  } catch (const sss::InputError&) {
    // A clean rejection.
  }
  return 0;
}
