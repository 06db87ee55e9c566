// The project's scene YAML (world::parseScene). Map files named by a scene resolve against a
// folder that does not exist, so a scene cannot make the harness read the machine's files.
#include "fuzz_support.hpp"
#include "hybridnav/world/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  return fuzz::rejectingInputErrors(
      [&] { world::parseScene(fuzz::bytesOf(data, size), "/nonexistent/fuzz/scene.yaml"); });
}
