// Helpers shared by every test program: paths to the shared data, temporary folders, small meshes.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/synth/arch_synth.hpp"

namespace orthoset::test {

/// ../shared next to the repository (CI and developers have it); empty path when absent.
std::filesystem::path shared_dir();
/// ../shared/data/scans, or empty when absent.
std::filesystem::path scans_dir();
/// A fresh, empty folder for this test (removed and recreated on each call with the same name).
std::filesystem::path temp_dir(const std::string& name);
/// Path to the built `orthoset` program.
std::filesystem::path cli_path();
/// Runs a shell command, returns its exit status; stdout+stderr go to *output when given.
int run_command(const std::string& command, std::string* output = nullptr);

/// Closed, outward-oriented unit-radius icosphere with `subdivisions` (0 = icosahedron, 20 faces).
Mesh icosphere(int subdivisions, double radius = 1.0, const Vec3& center = Vec3::Zero());
/// Closed, outward-oriented axis-aligned box [lo, hi] of 12 triangles.
Mesh box(const Vec3& lo, const Vec3& hi);
/// The synthetic arch the segmentation tests measure on: `orthoset synth --jaw JAW --seed SEED
/// --vertices VERTICES`, with `--open` unless `closed`.
SynthArch synthetic_arch(Jaw jaw, int seed, bool closed, int vertices = 20000);

}  // namespace orthoset::test

/// Skips the current test when ../shared/data is not there.
#define ORTHOSET_REQUIRE_SHARED_DATA()                                                  \
  do {                                                                                  \
    if (::orthoset::test::scans_dir().empty()) GTEST_SKIP() << "../shared/data absent"; \
  } while (0)
