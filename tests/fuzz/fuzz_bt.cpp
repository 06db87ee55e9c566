// OctoMap binary trees (`.bt`) through the guarded reader, mapping::OccupancyMap::fromBinary.
#include "fuzz_support.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  return fuzz::rejectingInputErrors([&] {
    const mapping::OccupancyMap map =
        mapping::OccupancyMap::fromBinary(fuzz::bytesOf(data, size), "fuzz.bt");
    (void)map.counts();
  });
}
