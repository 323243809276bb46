// libFuzzer target: see tests/fuzz/fuzz_inputs.h.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  rs::fuzz::Yaml(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
