#include <doctest/doctest.h>

#include "asiswalk/error.hpp"
#include "asiswalk/progress.hpp"

using namespace asiswalk;

TEST_CASE("FormatError names the file, the line, the byte and the problem") {
  FormatError e(FileKind::Scan, "scan.ply", 120, 7, "bad property");
  CHECK(std::string(e.what()) == "scan.ply, line 7, byte 120: bad property");
  CHECK(e.offset() == 120);
  CHECK(e.line() == 7);
  FormatError no_line(FileKind::Motion, "a.bvh", -1, 3, "x");
  CHECK(std::string(no_line.what()) == "a.bvh, line 3: x");
}

TEST_CASE("Progress throws Cancelled when the callback asks to stop") {
  int calls = 0;
  Progress keep_going([&](double, const std::string&) { ++calls; return true; });
  report(&keep_going, 0.5, "stage");
  CHECK(calls == 1);
  Progress stop([](double, const std::string&) { return false; });
  CHECK_THROWS_AS(report(&stop, 0.1, "stage"), Cancelled);
  report(nullptr, 0.1, "stage");  // no progress object: nothing happens
}
