// The project's scene YAML (world::parseScene). Relative map files named by a scene resolve
// against a folder that does not exist.
#include "fuzz_support.hpp"
#include "hybridnav/world/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  return fuzz::rejectingInputErrors(
      [&] { world::parseScene(fuzz::bytesOf(data, size), "/nonexistent/fuzz/scene.yaml"); });
}
