#include "test_support.hpp"

#include <array>
#include <cstdio>
#include <map>

namespace orthoset::test {

std::filesystem::path shared_dir() {
  std::filesystem::path p = ORTHOSET_SHARED_DIR;
  if (const char* env = std::getenv("ORTHOSET_SHARED_DIR")) p = env;
  return std::filesystem::is_directory(p) ? std::filesystem::canonical(p) : std::filesystem::path{};
}

std::filesystem::path scans_dir() {
  const auto s = shared_dir();
  if (s.empty()) return {};
  const auto p = s / "data" / "scans";
  return std::filesystem::is_directory(p) ? p : std::filesystem::path{};
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto p = std::filesystem::path(ORTHOSET_TEST_TMP) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

std::filesystem::path cli_path() {
  return ORTHOSET_CLI_PATH;
}

int run_command(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Mesh icosphere(int subdivisions, double radius, const Vec3& center) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : m.positions) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back(
          (m.positions[static_cast<size_t>(a)] + m.positions[static_cast<size_t>(b)]).normalized());
      return mid[key] = m.num_vertices() - 1;
    };
    std::vector<Face> next;
    for (const Face& f : m.faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.faces = std::move(next);
  }
  for (auto& p : m.positions) p = center + radius * p;
  return m;
}

Mesh box(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

SynthArch synthetic_arch(Jaw jaw, int seed, bool closed, int vertices) {
  SynthOptions o;
  o.seed = static_cast<std::uint64_t>(seed);
  o.closed = closed;
  o.target_vertices = vertices;
  return synthesize_arch(jaw, o);
}

}  // namespace orthoset::test
