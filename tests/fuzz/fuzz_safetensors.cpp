// safetensors files (policies, checkpoints): parsing and validation, then every tensor read
// back with its own dtype.
#include "fuzz_support.hpp"
#include "hybridnav/learning/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav::learning;
  return hybridnav::fuzz::rejectingInputErrors([&] {
    const SafeTensors st =
        SafeTensors::deserialize(hybridnav::fuzz::bytesOf(data, size), "fuzz.safetensors");
    for (const TensorData& t : st.tensors()) {
      switch (t.dtype) {
        case Dtype::F64:
          st.readAny<double>(t.name);
          break;
        case Dtype::F32:
          st.read<float>(t.name, t.shape);
          break;
        case Dtype::I64:
          st.readAny<std::int64_t>(t.name);
          break;
        case Dtype::U64:
          st.readAny<std::uint64_t>(t.name);
          break;
        case Dtype::U8:
          st.readAny<std::uint8_t>(t.name);
          break;
      }
    }
    SafeTensors::deserialize(st.serialize(), "fuzz.safetensors (written back)");
  });
}
