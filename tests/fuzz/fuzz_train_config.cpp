// Training config YAML (learning::parseTrainingConfig), then its validation and its JSON form.
#include <string>

#include "fuzz_support.hpp"
#include "hybridnav/learning/training/train_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hybridnav;
  return fuzz::rejectingInputErrors([&] {
    const learning::TrainingConfig c = learning::parseTrainingConfig(
        std::string(fuzz::bytesOf(data, size)), "fuzz.yaml", "/nonexistent/fuzz");
    c.validate();
    (void)learning::trainingConfigJson(c);
  });
}
