// ROS map_server map: the YAML description, then the line `#pgm`, then the PGM image's bytes.
#include "fuzz_support.hpp"
#include "hybridnav/world/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  const auto parts = fuzz::splitAt(fuzz::bytesOf(data, size), "\n#pgm\n");
  return fuzz::rejectingInputErrors(
      [&] { world::parseMapServer(parts.first, parts.second, "fuzz/map.yaml"); });
}
