// write_test_jsf OUT.jsf [PINGS [SAMPLES [dual]]]: writes the synthetic survey line of
// jsf_test_writer.h (default 120 pings of 500 samples, one subsystem) for the CLI tests.
#include <cstdio>
#include <exception>
#include <string>

#include "jsf/jsf_test_writer.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 5) {
    std::fprintf(stderr, "usage: write_test_jsf OUT.jsf [PINGS [SAMPLES [dual]]]\n");
    return 2;
  }
  try {
    const int pings = argc > 2 ? std::stoi(argv[2]) : 120;
    const int samples = argc > 3 ? std::stoi(argv[3]) : 500;
    const bool dual = argc > 4 && std::string(argv[4]) == "dual";
    sss::jsf::test::WriteBytes(argv[1], sss::jsf::test::SurveyLine(pings, samples, dual));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_test_jsf: %s\n", e.what());
    return 1;
  }
  return 0;
}
