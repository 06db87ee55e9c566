// Sensor corruption specs (world::Corruption::parse). A spec that parses must print as a spec
// that parses to the same text, and must damage a scan without crashing.
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "hybridnav/world/corruption.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  return fuzz::rejectingInputErrors([&] {
    world::Corruption c = world::Corruption::parse(fuzz::bytesOf(data, size));
    const std::string text = c.toString();
    if (world::Corruption::parse(text).toString() != text) std::abort();  // not a fixed point
    world::LidarSpec spec;
    spec.beams = 90;
    c.check(spec);
    std::vector<float> ranges(90, 5.0f);
    c.reset(7);
    c.apply(ranges, spec);
    c.apply(ranges, spec);
  });
}
