// Trajectory CSV (world::parseTrajectoryCsv), as `hybridnav score --trajectory` reads it.
#include "fuzz_support.hpp"
#include "hybridnav/world/scoring.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  return fuzz::rejectingInputErrors(
      [&] { world::parseTrajectoryCsv(fuzz::bytesOf(data, size), "fuzz.csv"); });
}
