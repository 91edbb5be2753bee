// Orthoset's typed exceptions: the only exceptions that cross a module boundary.
//
//   Error                 base of everything Orthoset throws (what() is a complete sentence for a user)
//   ├── IoError           a file could not be opened, read, written or renamed (path() names it)
//   │   └── FormatError   a file was read but its content is malformed (truncated, bad counts, NaN, ...)
//   ├── InvalidInput      an argument or in-memory data violates a documented precondition
//   ├── CaseError         an Orthoset case on disk is broken, truncated or of a newer schema
//   └── TopologyError     a mesh lacks a property an algorithm needs (manifold, closed, ...)
//
// Hot loops (haptic servo loop, per-frame code) never throw; they report through result structs.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace orthoset {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class IoError : public Error {
 public:
  IoError(const std::filesystem::path& path, const std::string& what)
      : Error(path.string() + ": " + what), path_(path) {}
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

class FormatError : public IoError {
 public:
  using IoError::IoError;
};

class InvalidInput : public Error {
 public:
  using Error::Error;
};

class CaseError : public IoError {
 public:
  using IoError::IoError;
};

class TopologyError : public Error {
 public:
  using Error::Error;
};

}  // namespace orthoset
