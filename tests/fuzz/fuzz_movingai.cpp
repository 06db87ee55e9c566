// MovingAI benchmark files: the same bytes as a `.map` and as a `.scen`.
#include "fuzz_support.hpp"
#include "hybridnav/world/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  const std::string_view text = fuzz::bytesOf(data, size);
  fuzz::rejectingInputErrors([&] { world::parseMovingAiMap(text, "fuzz.map"); });
  return fuzz::rejectingInputErrors([&] { world::parseMovingAiScen(text, "fuzz.map.scen"); });
}
