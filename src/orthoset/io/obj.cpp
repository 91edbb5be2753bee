#include "orthoset/io/obj.hpp"

#include <fmt/format.h>

#include <climits>
#include <cmath>
#include <vector>

#include "orthoset/io/parse_util.hpp"
#include "orthoset/io/read_checks.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

using io_detail::excerpt;
using io_detail::parse_number;

bool is_obj_keyword(std::string_view k) {
  return k == "v" || k == "vt" || k == "vn" || k == "vp" || k == "f" || k == "o" || k == "g" || k == "s" ||
         k == "l" || k == "p" || k == "mtllib" || k == "usemtl";
}

std::uint8_t channel(double v) {
  if (!(v >= 0.0)) return 0;
  if (v >= 1.0) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.0));
}

}  // namespace

bool looks_like_obj(std::string_view data) {
  io_detail::TextCursor c(data.substr(0, 4096));
  for (int statements = 0; statements < 8;) {
    c.skip_blanks();
    if (c.at_end()) return statements > 0;
    if (*c.p == '#') {
      c.next_line();
      continue;
    }
    const auto tok = c.token();
    if (!is_obj_keyword(tok)) return false;
    if (tok == "v" || tok == "f") return true;
    ++statements;
    c.next_line();
  }
  return true;
}

Mesh read_obj(std::string_view data, const std::string& name) {
  // Joins '\'-continued lines first (rare; only then is the buffer copied).
  std::string joined;
  if (data.find("\\\n") != std::string_view::npos || data.find("\\\r\n") != std::string_view::npos) {
    joined.reserve(data.size());
    for (size_t i = 0; i < data.size(); ++i) {
      if (data[i] == '\\' && i + 1 < data.size() && data[i + 1] == '\n') {
        joined += ' ';
        ++i;
      } else if (data[i] == '\\' && i + 2 < data.size() && data[i + 1] == '\r' && data[i + 2] == '\n') {
        joined += ' ';
        i += 2;
      } else {
        joined += data[i];
      }
    }
    data = joined;
  }
  Mesh m;
  std::vector<Color> colors;
  bool any_color = false;
  std::vector<int> poly;
  io_detail::TextCursor c(data);
  while (!c.at_end()) {
    c.skip_spaces();
    const size_t line = c.line;
    const auto kw = c.token();
    if (kw == "v") {
      double x[6];
      int n = 0;
      while (!c.at_line_end() && *c.p != '#') {
        const auto tok = c.token();
        if (n == 6 || !parse_number(tok, x[n])) {
          throw FormatError(name, fmt::format("line {}: bad vertex coordinate '{}'", line, excerpt(tok)));
        }
        ++n;
      }
      if (n < 3)
        throw FormatError(name, fmt::format("line {}: a vertex needs 3 coordinates, got {}", line, n));
      if (n == 5)
        throw FormatError(name, fmt::format("line {}: a vertex has 3, 4 or 6 numbers, got 5", line));
      m.positions.emplace_back(x[0], x[1], x[2]);
      if (n == 6) {
        any_color = true;
        colors.resize(m.positions.size() - 1);
        colors.push_back(Color{channel(x[3]), channel(x[4]), channel(x[5]), 255});
      } else if (any_color) {
        colors.emplace_back();
      }
    } else if (kw == "f") {
      poly.clear();
      const auto nv = static_cast<long long>(m.positions.size());
      while (!c.at_line_end() && *c.p != '#') {
        const auto tok = c.token();
        const auto slash = tok.find('/');
        long long idx = 0;
        if (!parse_number(tok.substr(0, slash), idx) || idx == 0) {
          throw FormatError(name, fmt::format("line {}: bad face index '{}'", line, excerpt(tok)));
        }
        const long long v = idx > 0 ? idx - 1 : nv + idx;
        if (v < 0 || v >= nv) {
          throw FormatError(name, fmt::format("line {}: face index {} is out of range ({} vertices so far)",
                                              line, idx, nv));
        }
        poly.push_back(static_cast<int>(v));
      }
      if (poly.size() < 3) {
        throw FormatError(
            name, fmt::format("line {}: a face needs at least 3 vertices, got {}", line, poly.size()));
      }
      for (size_t j = 1; j + 1 < poly.size(); ++j) m.faces.push_back({poly[0], poly[j], poly[j + 1]});
    } else if (kw.empty() || kw[0] == '#' || is_obj_keyword(kw) || kw == "cstype" || kw == "deg" ||
               kw == "curv" || kw == "surf" || kw == "parm" || kw == "end" || kw == "lod" ||
               kw == "shadow_obj" || kw == "trace_obj") {
      // read past
    } else {
      throw FormatError(name, fmt::format("line {}: unknown OBJ statement '{}'", line, excerpt(kw)));
    }
    if (m.positions.size() > static_cast<size_t>(INT_MAX) || m.faces.size() > static_cast<size_t>(INT_MAX)) {
      throw FormatError(name, "more vertices or faces than Orthoset supports");
    }
    c.next_line();
  }
  if (any_color) {
    colors.resize(m.positions.size());
    m.colors = std::move(colors);
  }
  io_detail::check_read_mesh(m, name);
  return m;
}

std::string write_obj(const Mesh& mesh) {
  std::string out = "# written by Orthoset\n";
  out.reserve(out.size() + 60 * mesh.positions.size() + 30 * mesh.faces.size());
  auto it = std::back_inserter(out);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    if (mesh.has_colors()) {
      const Color& c = mesh.colors[i];
      fmt::format_to(it, "v {} {} {} {} {} {}\n", p.x(), p.y(), p.z(), c.r / 255.0, c.g / 255.0, c.b / 255.0);
    } else {
      fmt::format_to(it, "v {} {} {}\n", p.x(), p.y(), p.z());
    }
  }
  if (mesh.has_normals()) {
    for (const Vec3& n : mesh.normals) fmt::format_to(it, "vn {} {} {}\n", n.x(), n.y(), n.z());
    for (const Face& f : mesh.faces) {
      fmt::format_to(it, "f {0}//{0} {1}//{1} {2}//{2}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
  } else {
    for (const Face& f : mesh.faces) fmt::format_to(it, "f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
  }
  return out;
}

}  // namespace orthoset
