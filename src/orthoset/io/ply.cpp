#include "orthoset/io/ply.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "orthoset/io/parse_util.hpp"
#include "orthoset/io/read_checks.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

using io_detail::excerpt;
using io_detail::load;
using io_detail::parse_number;

enum class PlyType : std::uint8_t {
  kNone,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
    case PlyType::kNone:
      break;
  }
  return 0;
}

bool is_float(PlyType t) {
  return t == PlyType::kFloat32 || t == PlyType::kFloat64;
}

PlyType parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::kInt8;
  if (s == "uchar" || s == "uint8") return PlyType::kUint8;
  if (s == "short" || s == "int16") return PlyType::kInt16;
  if (s == "ushort" || s == "uint16") return PlyType::kUint16;
  if (s == "int" || s == "int32") return PlyType::kInt32;
  if (s == "uint" || s == "uint32") return PlyType::kUint32;
  if (s == "float" || s == "float32") return PlyType::kFloat32;
  if (s == "double" || s == "float64") return PlyType::kFloat64;
  return PlyType::kNone;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kNone;        // value type (list items for lists)
  PlyType count_type = PlyType::kNone;  // set for lists
  bool is_list() const { return count_type != PlyType::kNone; }
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
};

enum class PlyFormat { kAscii, kBinaryLe, kBinaryBe };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t data_offset = 0;  // first byte after end_header's newline
};

PlyHeader parse_header(std::string_view data, const std::string& name) {
  PlyHeader h;
  io_detail::TextCursor c(data);
  if (c.token() != "ply") throw FormatError(name, "not a PLY file (the first line is not 'ply')");
  c.next_line();
  bool have_format = false;
  bool done = false;
  while (!c.at_end()) {
    const size_t line = c.line;
    const std::string_view kw = c.token();
    if (kw == "end_header") {
      // The data starts after this line's newline.
      while (c.p < c.end && *c.p != '\n') ++c.p;
      if (c.p >= c.end) {
        h.data_offset = data.size();
      } else {
        h.data_offset = static_cast<size_t>(c.p + 1 - data.data());
      }
      done = true;
      break;
    }
    if (kw == "format") {
      const auto f = c.token();
      if (f == "ascii") {
        h.format = PlyFormat::kAscii;
      } else if (f == "binary_little_endian") {
        h.format = PlyFormat::kBinaryLe;
      } else if (f == "binary_big_endian") {
        h.format = PlyFormat::kBinaryBe;
      } else {
        throw FormatError(name, fmt::format("header line {}: unknown format '{}'", line, excerpt(f)));
      }
      have_format = true;
    } else if (kw == "element") {
      PlyElement e;
      e.name = std::string(c.token());
      const auto count = c.token();
      if (e.name.empty() || !parse_number(count, e.count)) {
        throw FormatError(name, fmt::format("header line {}: expected 'element NAME COUNT'", line));
      }
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) {
        throw FormatError(name, fmt::format("header line {}: property before any element", line));
      }
      PlyProperty p;
      auto t = c.token();
      if (t == "list") {
        p.count_type = parse_type(c.token());
        t = c.token();
        if (p.count_type == PlyType::kNone || is_float(p.count_type)) {
          throw FormatError(name,
                            fmt::format("header line {}: a list count must have an integer type", line));
        }
      }
      p.type = parse_type(t);
      if (p.type == PlyType::kNone) {
        throw FormatError(name, fmt::format("header line {}: unknown property type '{}'", line, excerpt(t)));
      }
      p.name = std::string(c.token());
      if (p.name.empty())
        throw FormatError(name, fmt::format("header line {}: property without a name", line));
      h.elements.back().props.push_back(std::move(p));
    } else if (kw == "comment" || kw == "obj_info" || kw.empty()) {
      // ignored
    } else {
      throw FormatError(name, fmt::format("header line {}: unknown keyword '{}'", line, excerpt(kw)));
    }
    c.next_line();
  }
  if (!done) throw FormatError(name, "truncated header (no 'end_header' line)");
  if (!have_format) throw FormatError(name, "the header has no 'format' line");
  return h;
}

// ---- value sources: the same element loop reads binary and ASCII data ----

class BinarySource {
 public:
  BinarySource(std::string_view data, size_t offset, bool big_endian)
      : p_(data.data() + offset), end_(data.data() + data.size()), be_(big_endian) {}

  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  bool ascii() const { return false; }

  bool read_double(PlyType t, double& out) {
    const size_t n = type_size(t);
    if (remaining() < n) return fail_end();
    std::int64_t i = 0;
    if (load_integer(t, i)) {
      out = static_cast<double>(i);
    } else if (t == PlyType::kFloat32) {
      out = load<float>(p_, be_);
    } else if (t == PlyType::kFloat64) {
      out = load<double>(p_, be_);
    }
    p_ += n;
    return true;
  }

  bool read_int(PlyType t, std::int64_t& out) {
    const size_t n = type_size(t);
    if (remaining() < n) return fail_end();
    if (t == PlyType::kFloat32 || t == PlyType::kFloat64) {
      double d = 0;
      if (!read_double(t, d)) return false;
      return to_int(d, out);
    }
    load_integer(t, out);
    p_ += n;
    return true;
  }

  bool skip(PlyType t) {
    const size_t n = type_size(t);
    if (remaining() < n) return fail_end();
    p_ += n;
    return true;
  }

  bool ended() const { return ended_; }
  std::string bad_token() const { return {}; }

 private:
  // The integer at p_ of an integer type (false, out untouched, for the float types and kNone).
  bool load_integer(PlyType t, std::int64_t& out) const {
    switch (t) {
      case PlyType::kInt8:
        out = load<std::int8_t>(p_, be_);
        return true;
      case PlyType::kUint8:
        out = load<std::uint8_t>(p_, be_);
        return true;
      case PlyType::kInt16:
        out = load<std::int16_t>(p_, be_);
        return true;
      case PlyType::kUint16:
        out = load<std::uint16_t>(p_, be_);
        return true;
      case PlyType::kInt32:
        out = load<std::int32_t>(p_, be_);
        return true;
      case PlyType::kUint32:
        out = load<std::uint32_t>(p_, be_);
        return true;
      default:
        return false;
    }
  }
  bool fail_end() {
    ended_ = true;
    return false;
  }
  static bool to_int(double d, std::int64_t& out) {
    if (!(d >= -9.0e18 && d <= 9.0e18) || d != std::floor(d)) return false;
    out = static_cast<std::int64_t>(d);
    return true;
  }
  const char* p_;
  const char* end_;
  bool be_;
  bool ended_ = false;
};

class AsciiSource {
 public:
  AsciiSource(std::string_view data, size_t offset) : c_(data.substr(offset)) {}

  size_t remaining() const { return static_cast<size_t>(c_.end - c_.p); }
  bool ascii() const { return true; }

  bool read_double(PlyType, double& out) {
    const auto tok = next();
    if (tok.empty()) return false;
    if (parse_number(tok, out)) return true;
    bad_ = std::string(tok);
    return false;
  }
  bool read_int(PlyType, std::int64_t& out) {
    const auto tok = next();
    if (tok.empty()) return false;
    if (parse_number(tok, out)) return true;
    double d = 0;
    if (parse_number(tok, d) && d == std::floor(d) && std::abs(d) < 9.0e18) {
      out = static_cast<std::int64_t>(d);
      return true;
    }
    bad_ = std::string(tok);
    return false;
  }
  bool skip(PlyType) { return !next().empty(); }
  bool ended() const { return bad_.empty(); }
  std::string bad_token() const { return bad_; }

 private:
  std::string_view next() { return c_.token_any_line(); }
  io_detail::TextCursor c_;
  std::string bad_;
};

// Which vertex property feeds which attribute.
enum class Slot : std::uint8_t { kSkip, kX, kY, kZ, kNx, kNy, kNz, kR, kG, kB, kA };

Slot vertex_slot(const std::string& n) {
  if (n == "x") return Slot::kX;
  if (n == "y") return Slot::kY;
  if (n == "z") return Slot::kZ;
  if (n == "nx") return Slot::kNx;
  if (n == "ny") return Slot::kNy;
  if (n == "nz") return Slot::kNz;
  if (n == "red" || n == "r" || n == "diffuse_red") return Slot::kR;
  if (n == "green" || n == "g" || n == "diffuse_green") return Slot::kG;
  if (n == "blue" || n == "b" || n == "diffuse_blue") return Slot::kB;
  if (n == "alpha" || n == "a" || n == "diffuse_alpha") return Slot::kA;
  return Slot::kSkip;
}

std::uint8_t to_channel(double v, PlyType t) {
  double scaled = v;
  if (is_float(t)) {
    scaled = v * 255.0;
  } else if (t == PlyType::kUint16 || t == PlyType::kInt16) {
    scaled = v / 257.0;
  }
  if (!(scaled >= 0.0)) return 0;  // also NaN
  if (scaled >= 255.0) return 255;
  return static_cast<std::uint8_t>(std::lround(scaled));
}

class PlyReader {
 public:
  PlyReader(std::string_view data, const std::string& name) : data_(data), name_(name) {}

  Mesh read() {
    const PlyHeader h = parse_header(data_, name_);
    const PlyElement* vertex = nullptr;
    const PlyElement* face = nullptr;
    for (const auto& e : h.elements) {
      if (e.name == "vertex" && !vertex) vertex = &e;
      if (e.name == "face" && !face) face = &e;
    }
    if (!vertex) throw FormatError(name_, "the header declares no 'vertex' element");
    check_vertex_element(*vertex);
    if (!face) throw FormatError(name_, "the mesh is empty (the header declares no 'face' element)");
    face_list_ = face_list_property(*face);
    if (h.format == PlyFormat::kAscii) {
      AsciiSource src(data_, h.data_offset);
      read_elements(h, src);
    } else {
      BinarySource src(data_, h.data_offset, h.format == PlyFormat::kBinaryBe);
      read_elements(h, src);
    }
    io_detail::check_read_mesh(mesh_, name_);
    return std::move(mesh_);
  }

 private:
  void check_vertex_element(const PlyElement& e) {
    bool x = false, y = false, z = false;
    int normals = 0, colours = 0;
    for (const auto& p : e.props) {
      const Slot s = vertex_slot(p.name);
      if (s != Slot::kSkip && p.is_list()) {
        throw FormatError(name_,
                          fmt::format("vertex property '{}' is a list, expected a scalar", excerpt(p.name)));
      }
      x |= s == Slot::kX;
      y |= s == Slot::kY;
      z |= s == Slot::kZ;
      normals += (s == Slot::kNx || s == Slot::kNy || s == Slot::kNz) ? 1 : 0;
      colours += (s == Slot::kR || s == Slot::kG || s == Slot::kB) ? 1 : 0;
    }
    if (!x || !y || !z) throw FormatError(name_, "the vertex element lacks one of the properties x, y, z");
    has_normals_ = normals == 3;
    has_colors_ = colours == 3;
  }

  int face_list_property(const PlyElement& e) {
    for (size_t i = 0; i < e.props.size(); ++i) {
      const auto& p = e.props[i];
      if ((p.name == "vertex_indices" || p.name == "vertex_index") && p.is_list()) {
        if (is_float(p.type)) throw FormatError(name_, "face vertex indices must have an integer type");
        return static_cast<int>(i);
      }
    }
    throw FormatError(name_, "the face element has no 'vertex_indices' list");
  }

  /// Smallest number of bytes one element can take: counts against the file size before allocating.
  static size_t min_bytes(const PlyElement& e, bool ascii) {
    size_t n = 0;
    for (const auto& p : e.props)
      n += ascii ? 2 : (p.is_list() ? type_size(p.count_type) : type_size(p.type));
    return n;
  }

  template <class Source>
  void read_elements(const PlyHeader& h, Source& src) {
    for (const auto& e : h.elements) {
      if (e.count == 0) continue;
      const size_t need = min_bytes(e, src.ascii());
      if (need == 0) throw FormatError(name_, fmt::format("element '{}' has no properties", excerpt(e.name)));
      // +1: the last ASCII value needs no separator.
      if (e.count > (src.remaining() + 1) / need) {
        throw FormatError(
            name_, fmt::format("the header claims {} {} elements (at least {} bytes) but only {} bytes "
                               "follow the header: truncated file or wrong count",
                               e.count, excerpt(e.name), e.count * need, src.remaining()));
      }
      if (e.count > static_cast<std::uint64_t>(INT_MAX)) {
        throw FormatError(
            name_, fmt::format("{} {} elements is more than Orthoset supports", e.count, excerpt(e.name)));
      }
      if (e.name == "vertex" && mesh_.positions.empty()) {
        read_vertices(e, src);
      } else if (e.name == "face" && !faces_done_) {
        read_faces(e, src);
      } else {
        skip_element(e, src);
      }
    }
  }

  template <class Source>
  [[noreturn]] void fail(const Source& src, const PlyElement& e, std::uint64_t index, const PlyProperty& p) {
    if (src.ended()) {
      throw FormatError(name_, fmt::format("truncated: the file ends inside {} {} of {} (property '{}')",
                                           e.name, index, e.count, excerpt(p.name)));
    }
    throw FormatError(name_, fmt::format("{} {}: property '{}' is not a number ('{}')", e.name, index,
                                         excerpt(p.name), excerpt(src.bad_token())));
  }

  template <class Source>
  void skip_property(Source& src, const PlyElement& e, std::uint64_t i, const PlyProperty& p) {
    if (!p.is_list()) {
      if (!src.skip(p.type)) fail(src, e, i, p);
      return;
    }
    std::int64_t n = 0;
    if (!src.read_int(p.count_type, n)) fail(src, e, i, p);
    if (n < 0) throw FormatError(name_, fmt::format("{} {}: negative list length {}", e.name, i, n));
    if (!src.ascii() && static_cast<std::uint64_t>(n) * type_size(p.type) > src.remaining()) {
      throw FormatError(name_, fmt::format("truncated: the file ends inside {} {} of {} (property '{}')",
                                           e.name, i, e.count, excerpt(p.name)));
    }
    for (std::int64_t k = 0; k < n; ++k) {
      if (!src.skip(p.type)) fail(src, e, i, p);
    }
  }

  template <class Source>
  void skip_element(const PlyElement& e, Source& src) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const auto& p : e.props) skip_property(src, e, i, p);
    }
  }

  template <class Source>
  void read_vertices(const PlyElement& e, Source& src) {
    const size_t n = static_cast<size_t>(e.count);
    std::vector<Slot> slots;
    for (const auto& p : e.props) slots.push_back(vertex_slot(p.name));
    mesh_.positions.resize(n);
    if (has_normals_) mesh_.normals.resize(n);
    if (has_colors_) mesh_.colors.resize(n);
    for (size_t i = 0; i < n; ++i) {
      Vec3& pos = mesh_.positions[i];
      for (size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        const Slot s = slots[k];
        if (s == Slot::kSkip || p.is_list()) {
          skip_property(src, e, i, p);
          continue;
        }
        double v = 0;
        if (!src.read_double(p.type, v)) fail(src, e, i, p);
        switch (s) {
          case Slot::kX:
            pos.x() = v;
            break;
          case Slot::kY:
            pos.y() = v;
            break;
          case Slot::kZ:
            pos.z() = v;
            break;
          case Slot::kNx:
            if (has_normals_) mesh_.normals[i].x() = v;
            break;
          case Slot::kNy:
            if (has_normals_) mesh_.normals[i].y() = v;
            break;
          case Slot::kNz:
            if (has_normals_) mesh_.normals[i].z() = v;
            break;
          case Slot::kR:
            if (has_colors_) mesh_.colors[i].r = to_channel(v, p.type);
            break;
          case Slot::kG:
            if (has_colors_) mesh_.colors[i].g = to_channel(v, p.type);
            break;
          case Slot::kB:
            if (has_colors_) mesh_.colors[i].b = to_channel(v, p.type);
            break;
          case Slot::kA:
            if (has_colors_) mesh_.colors[i].a = to_channel(v, p.type);
            break;
          case Slot::kSkip:
            break;
        }
      }
    }
  }

  template <class Source>
  void read_faces(const PlyElement& e, Source& src) {
    faces_done_ = true;
    mesh_.faces.reserve(static_cast<size_t>(e.count));
    const auto list = static_cast<size_t>(face_list_);
    std::vector<int> poly;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        if (k != list) {
          skip_property(src, e, i, p);
          continue;
        }
        std::int64_t n = 0;
        if (!src.read_int(p.count_type, n)) fail(src, e, i, p);
        if (n < 3)
          throw FormatError(name_, fmt::format("face {} has {} vertices (a face needs at least 3)", i, n));
        if (!src.ascii() && static_cast<std::uint64_t>(n) * type_size(p.type) > src.remaining()) {
          throw FormatError(name_, fmt::format("truncated: the file ends inside face {} of {}", i, e.count));
        }
        poly.clear();
        for (std::int64_t j = 0; j < n; ++j) {
          std::int64_t v = 0;
          if (!src.read_int(p.type, v)) fail(src, e, i, p);
          if (v < 0 || v > INT_MAX) {
            throw FormatError(name_, fmt::format("face {} references vertex {}, out of range", i, v));
          }
          poly.push_back(static_cast<int>(v));
        }
        for (size_t j = 1; j + 1 < poly.size(); ++j) mesh_.faces.push_back({poly[0], poly[j], poly[j + 1]});
      }
    }
  }

  std::string_view data_;
  const std::string& name_;
  Mesh mesh_;
  int face_list_ = -1;
  bool has_normals_ = false;
  bool has_colors_ = false;
  bool faces_done_ = false;
};

bool exactly_float(const Mesh& m) {
  for (const auto& p : m.positions) {
    for (int k = 0; k < 3; ++k) {
      const double v = p[k];
      if (static_cast<double>(static_cast<float>(v)) != v) return false;
    }
  }
  return true;
}

}  // namespace

bool looks_like_ply(std::string_view data) {
  return data.size() >= 4 && data.substr(0, 3) == "ply" && (data[3] == '\n' || data[3] == '\r');
}

Mesh read_ply(std::string_view data, const std::string& name) {
  return PlyReader(data, name).read();
}

std::string write_ply_binary(const Mesh& mesh) {
  const bool as_float = exactly_float(mesh);
  const bool alpha =
      std::any_of(mesh.colors.begin(), mesh.colors.end(), [](const Color& c) { return c.a != 255; });
  std::string out;
  out += "ply\nformat binary_little_endian 1.0\ncomment written by Orthoset\n";
  out += fmt::format("element vertex {}\n", mesh.positions.size());
  const char* t = as_float ? "float" : "double";
  out += fmt::format("property {0} x\nproperty {0} y\nproperty {0} z\n", t);
  if (mesh.has_normals()) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (mesh.has_colors()) {
    out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (alpha) out += "property uchar alpha\n";
  }
  out +=
      fmt::format("element face {}\nproperty list uchar int vertex_indices\nend_header\n", mesh.faces.size());
  const size_t per_vertex =
      (as_float ? 12 : 24) + (mesh.has_normals() ? 12 : 0) + (mesh.has_colors() ? (alpha ? 4 : 3) : 0);
  out.reserve(out.size() + per_vertex * mesh.positions.size() + 13 * mesh.faces.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    for (int k = 0; k < 3; ++k) {
      if (as_float) {
        io_detail::store_le(out, static_cast<float>(p[k]));
      } else {
        io_detail::store_le(out, p[k]);
      }
    }
    if (mesh.has_normals()) {
      for (int k = 0; k < 3; ++k) io_detail::store_le(out, static_cast<float>(mesh.normals[i][k]));
    }
    if (mesh.has_colors()) {
      const Color& c = mesh.colors[i];
      out += static_cast<char>(c.r);
      out += static_cast<char>(c.g);
      out += static_cast<char>(c.b);
      if (alpha) out += static_cast<char>(c.a);
    }
  }
  for (const Face& f : mesh.faces) {
    out += static_cast<char>(3);
    for (int v : f) io_detail::store_le(out, static_cast<std::int32_t>(v));
  }
  return out;
}

}  // namespace orthoset
