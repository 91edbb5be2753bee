// Shared by the io tests: exception-message checks and small meshes with attributes.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/mesh.hpp"

namespace orthoset::test {

/// Runs fn, expects a FormatError whose message contains every one of `parts`; returns the message.
inline std::string expect_format_error(const std::function<void()>& fn,
                                       std::initializer_list<std::string> parts) {
  try {
    fn();
  } catch (const FormatError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message: " << msg << "\nmissing: " << p;
    return msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected FormatError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected FormatError, nothing was thrown";
  return {};
}

inline void expect_same_mesh(const Mesh& a, const Mesh& b, double tol = 0.0) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t i = 0; i < a.positions.size(); ++i) {
    ASSERT_LE((a.positions[i] - b.positions[i]).cwiseAbs().maxCoeff(), tol) << "vertex " << i;
  }
  for (size_t f = 0; f < a.faces.size(); ++f) ASSERT_EQ(a.faces[f], b.faces[f]) << "face " << f;
}

}  // namespace orthoset::test
