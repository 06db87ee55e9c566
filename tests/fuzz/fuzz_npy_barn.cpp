// NumPy `.npy` files and BARN worlds. The input holds one or two `.npy` files (a second one
// starts at the second NumPy magic): with two, they are a BARN world's grid and path; with
// one, it is tried as a BARN grid (with a one-cell path) and as a BARN path (with an empty
// grid). Every world that loads is also turned into its scene.
#include <string>

#include "fuzz_support.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/npy.hpp"

using namespace hybridnav;

namespace {

world::NpyArray emptyGrid() {
  world::NpyArray a;
  a.shape = {30, 30};
  a.data.assign(900, 0.0);
  a.dtype = "<i8";
  return a;
}

world::NpyArray oneCellPath() {
  world::NpyArray a;
  a.shape = {1, 2};
  a.data = {15.0, 15.0};
  a.dtype = "<i8";
  return a;
}

void loadWorld(const world::NpyArray& grid, const world::NpyArray& path) {
  const world::BarnWorld w = world::barnWorldFromArrays(grid, path, 0, "grid.npy", "path.npy");
  world::barnScene(w);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = fuzz::bytesOf(data, size);
  const std::string_view magic("\x93NUMPY", 6);
  const std::size_t second = bytes.size() > 6 ? bytes.find(magic, 6) : std::string_view::npos;
  if (second != std::string_view::npos) {
    return fuzz::rejectingInputErrors([&] {
      const world::NpyArray grid = world::parseNpy(bytes.substr(0, second), "grid.npy");
      loadWorld(grid, world::parseNpy(bytes.substr(second), "path.npy"));
    });
  }
  world::NpyArray a;
  try {
    a = world::parseNpy(bytes, "fuzz.npy");
  } catch (const core::InputError&) {
    return 0;
  }
  fuzz::rejectingInputErrors([&] { loadWorld(a, oneCellPath()); });
  return fuzz::rejectingInputErrors([&] { loadWorld(emptyGrid(), a); });
}
