// safetensors files (policies, checkpoints): parsing and validation, then every tensor read
// back with its own dtype.
#include "fuzz_support.hpp"
#include "hybridnav/nn/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace nn = hybridnav::nn;
  return hybridnav::fuzz::rejectingInputErrors([&] {
    const nn::SafeTensors st =
        nn::SafeTensors::deserialize(hybridnav::fuzz::bytesOf(data, size), "fuzz.safetensors");
    for (const nn::TensorData& t : st.tensors()) {
      switch (t.dtype) {
        case nn::Dtype::F64:
          st.readAny<double>(t.name);
          break;
        case nn::Dtype::F32:
          st.read<float>(t.name, t.shape);
          break;
        case nn::Dtype::I64:
          st.readAny<std::int64_t>(t.name);
          break;
        case nn::Dtype::U64:
          st.readAny<std::uint64_t>(t.name);
          break;
        case nn::Dtype::U8:
          st.readAny<std::uint8_t>(t.name);
          break;
      }
    }
    nn::SafeTensors::deserialize(st.serialize(), "fuzz.safetensors (written back)");
  });
}
