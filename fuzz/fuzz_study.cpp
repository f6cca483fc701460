// Fuzz target: the study-file parser. Any input must parse or be refused with InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rths/error.hpp"
#include "rths/study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rths::Study s = rths::Study::from_text(text, "fuzz.toml");
    (void)s.hash();
  } catch (const rths::InputError&) {
  }
  return 0;
}
