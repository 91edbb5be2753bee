#include "orthoset/io/stl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "orthoset/io/parse_util.hpp"
#include "orthoset/io/read_checks.hpp"
#include "orthoset/io/weld.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

using io_detail::excerpt;
using io_detail::load;

constexpr size_t kHeader = 84;
constexpr size_t kTriangle = 50;

bool starts_with_solid(std::string_view d) {
  size_t i = 0;
  while (i < d.size() && io_detail::is_blank(d[i])) ++i;
  if (d.size() - i < 5) return false;
  for (size_t k = 0; k < 5; ++k) {
    if (std::tolower(static_cast<unsigned char>(d[i + k])) != "solid"[k]) return false;
  }
  return true;
}

Mesh finish(std::vector<Vec3>& corners, const std::string& name, const ReadOptions& options) {
  if (corners.empty()) throw FormatError(name, "the mesh is empty (no triangles)");
  for (size_t i = 0; i < corners.size(); ++i) {
    if (!corners[i].allFinite()) {
      const Vec3& p = corners[i];
      throw FormatError(name, fmt::format("triangle {} has a non-finite coordinate ({}, {}, {})", i / 3,
                                          p.x(), p.y(), p.z()));
    }
  }
  Mesh m;
  const size_t nt = corners.size() / 3;
  m.faces.resize(nt);
  if (options.weld_tolerance < 0.0) {
    for (size_t t = 0; t < nt; ++t) {
      const int b = static_cast<int>(3 * t);
      m.faces[t] = {b, b + 1, b + 2};
    }
    m.positions = std::move(corners);
  } else {
    WeldResult w = weld_points(corners, options.weld_tolerance);
    for (size_t t = 0; t < nt; ++t) m.faces[t] = {w.remap[3 * t], w.remap[3 * t + 1], w.remap[3 * t + 2]};
    m.positions = std::move(w.positions);
  }
  io_detail::check_read_mesh(m, name);
  return m;
}

Mesh read_binary(std::string_view d, const std::string& name, const ReadOptions& options) {
  if (d.size() < kHeader) {
    throw FormatError(
        name, fmt::format("truncated binary STL: {} bytes, shorter than the 84-byte header", d.size()));
  }
  const std::uint32_t n = load<std::uint32_t>(d.data() + 80, false);
  const std::uint64_t expected = kHeader + std::uint64_t{kTriangle} * n;
  if (expected != d.size()) {
    throw FormatError(
        name, fmt::format("binary STL header says {} triangles ({} bytes) but the file has {} bytes{}", n,
                          expected, d.size(), expected > d.size() ? ": truncated or wrong count" : ""));
  }
  std::vector<Vec3> corners(3 * static_cast<size_t>(n));
  const char* p = d.data() + kHeader;
  for (size_t t = 0; t < n; ++t, p += kTriangle) {
    float f[9];
    std::memcpy(f, p + 12, sizeof(f));  // skip the normal; little-endian on every supported platform
    for (size_t k = 0; k < 3; ++k) {
      corners[3 * t + k] = Vec3(f[3 * k], f[3 * k + 1], f[3 * k + 2]);
    }
  }
  return finish(corners, name, options);
}

Mesh read_ascii(std::string_view d, const std::string& name, const ReadOptions& options) {
  io_detail::TextCursor c(d);
  std::vector<Vec3> corners;
  std::vector<Vec3> loop;
  bool in_facet = false, ended = false;
  size_t facet_line = 0;
  auto close_loop = [&] {
    if (loop.size() < 3) {
      throw FormatError(
          name, fmt::format("the facet at line {} has {} vertices (needs 3)", facet_line, loop.size()));
    }
    for (size_t j = 1; j + 1 < loop.size(); ++j) {
      corners.push_back(loop[0]);
      corners.push_back(loop[j]);
      corners.push_back(loop[j + 1]);
    }
    loop.clear();
  };
  for (;;) {
    const std::string_view tok = c.token_any_line();
    if (tok.empty()) break;
    if (tok == "vertex") {
      if (!in_facet) throw FormatError(name, fmt::format("line {}: 'vertex' outside a facet", c.line));
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        const auto num = c.token();
        if (!io_detail::parse_number(num, v[k])) {
          throw FormatError(name, fmt::format("line {}: expected three vertex coordinates, got '{}'", c.line,
                                              excerpt(num)));
        }
      }
      loop.push_back(v);
    } else if (tok == "facet") {
      if (in_facet)
        throw FormatError(name, fmt::format("line {}: 'facet' before the previous 'endfacet'", c.line));
      in_facet = true;
      facet_line = c.line;
      c.next_line();  // "normal nx ny nz": ignored
    } else if (tok == "endfacet") {
      if (!in_facet) throw FormatError(name, fmt::format("line {}: 'endfacet' without 'facet'", c.line));
      close_loop();
      in_facet = false;
    } else if (tok == "endsolid") {
      if (in_facet) throw FormatError(name, fmt::format("line {}: 'endsolid' inside a facet", c.line));
      ended = true;
      c.next_line();
    } else if (tok == "solid") {
      ended = false;
      c.next_line();  // the solid's name
    } else if (tok == "outer" || tok == "loop" || tok == "endloop") {
      // structure words without content
    } else {
      throw FormatError(name, fmt::format("line {}: unexpected '{}' in ASCII STL", c.line, excerpt(tok)));
    }
  }
  if (in_facet)
    throw FormatError(name, fmt::format("truncated: the file ends inside the facet at line {}", facet_line));
  if (!ended) throw FormatError(name, "truncated ASCII STL: no 'endsolid' at the end");
  return finish(corners, name, options);
}

}  // namespace

bool looks_binary(std::string_view d) {
  // Binary data (floats, counts) holds control bytes within its first kilobyte; text (UTF-8 too) does not.
  const size_t n = std::min<size_t>(d.size(), 1024);
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(d[i]);
    if (c < 32 && !io_detail::is_blank(d[i])) return true;
  }
  return false;
}

MeshFormat detect_stl(std::string_view d) {
  return detect_stl(d, d.size());
}

MeshFormat detect_stl(std::string_view d, std::uint64_t file_size) {
  if (d.size() >= kHeader) {
    const std::uint32_t n = load<std::uint32_t>(d.data() + 80, false);
    if (kHeader + std::uint64_t{kTriangle} * n == file_size) return MeshFormat::kStlBinary;
  }
  if (starts_with_solid(d)) return looks_binary(d) ? MeshFormat::kStlBinary : MeshFormat::kStlAscii;
  return MeshFormat::kUnknown;
}

Mesh read_stl(std::string_view data, const std::string& name, const ReadOptions& options) {
  const MeshFormat f = detect_stl(data);
  // kUnknown: read as binary, whose checks say what is wrong.
  if (f == MeshFormat::kStlAscii) return read_ascii(data, name, options);
  return read_binary(data, name, options);
}

std::string write_stl_binary(const Mesh& mesh) {
  std::string out(80, '\0');
  const char title[] = "binary STL written by Orthoset";
  std::memcpy(out.data(), title, sizeof(title) - 1);
  out.reserve(kHeader + kTriangle * mesh.faces.size());
  io_detail::store_le(out, static_cast<std::uint32_t>(mesh.faces.size()));
  for (const Face& f : mesh.faces) {
    const Vec3& a = mesh.positions[static_cast<size_t>(f[0])];
    const Vec3& b = mesh.positions[static_cast<size_t>(f[1])];
    const Vec3& c = mesh.positions[static_cast<size_t>(f[2])];
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0 ? Vec3(n / len) : Vec3::Zero();
    for (int k = 0; k < 3; ++k) io_detail::store_le(out, static_cast<float>(n[k]));
    for (const Vec3* p : {&a, &b, &c}) {
      for (int k = 0; k < 3; ++k) io_detail::store_le(out, static_cast<float>((*p)[k]));
    }
    io_detail::store_le(out, std::uint16_t{0});
  }
  return out;
}

}  // namespace orthoset
