// libFuzzer target for the case reader (load_case): the input is written as a case folder's case.json
// (one folder per process) and the case is loaded; a case or CaseError / IoError, nothing else.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "orthoset/caseio/case.hpp"
#include "orthoset/mesh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  struct Folder {  // removed again when the fuzzer exits
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("orthoset-case-fuzz-" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder scratch;
  const std::filesystem::path& folder = scratch.path;
  {
    std::ofstream out(folder / orthoset::kCaseManifestName, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)orthoset::load_case(folder);
  } catch (const orthoset::IoError&) {  // CaseError and FormatError are IoErrors
  }
  return 0;
}
