// report_fixture DIR: writes the fake run, sweep and gate folders with their reports
// (tests/eval/report/report_fixture.h) for the browser check.
#include <cstdio>
#include <exception>

#include "tests/eval/report/report_fixture.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: report_fixture DIR\n");
    return 2;
  }
  try {
    ffd::eval::testing::WriteFakeOutputs(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "report_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
