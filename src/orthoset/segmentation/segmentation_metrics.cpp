#include "orthoset/segmentation/segmentation_metrics.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "orthoset/io/json_integer.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

std::string read_file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open the label file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<int> int_array(const nlohmann::json& a, const std::filesystem::path& path,
                           const std::string& key) {
  if (!a.is_array()) throw FormatError(path, "\"" + key + "\" must be a list of integers");
  std::vector<int> out;
  out.reserve(a.size());
  for (const auto& x : a) {
    if (x.is_number_integer()) {
      const long long v = json_integer(x).value_or(std::numeric_limits<long long>::max());
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        throw FormatError(path, "\"" + key + "\" holds an integer out of range");
      out.push_back(static_cast<int>(v));
    } else if (x.is_boolean())  // Python's json: true is an int
      out.push_back(x.get<bool>() ? 1 : 0);
    else
      throw FormatError(path, "\"" + key + "\" must be a list of integers");
  }
  return out;
}

/// Groups as the reference's groups(): key -> vertex list, keys ascending.
std::map<int, std::vector<int>> tooth_groups(const std::vector<int>& labels,
                                             const std::optional<std::vector<int>>& inst) {
  const bool use_inst = inst && std::any_of(inst->begin(), inst->end(), [](int k) { return k != 0; });
  const std::vector<int>& src = use_inst ? *inst : labels;
  std::map<int, std::vector<int>> g;
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != 0 && src[i] != 0) g[src[i]].push_back(static_cast<int>(i));
  return g;
}

/// Most frequent label over idx, the smallest on a tie.
int majority(const std::vector<int>& labels, const std::vector<int>& idx) {
  std::map<int, int> c;
  for (int i : idx) ++c[labels[static_cast<size_t>(i)]];
  int best = 0, top = -1;
  for (const auto& [k, n] : c)
    if (n > top) top = n, best = k;
  return best;
}

void centroid_metrics(const std::vector<Vec3>& V, const std::vector<int>& G,
                      const std::optional<std::vector<int>>& GI, const std::vector<int>& P,
                      const std::vector<int>& PI, const std::set<int>& mixed, SegmentationScore& res) {
  const std::vector<int>& gi = GI ? *GI : G;
  struct Tooth {
    int label = 0;
    Vec3 c = Vec3::Zero(), size = Vec3::Zero();
  };
  std::map<int, std::vector<int>> gidx, pidx;
  for (size_t i = 0; i < gi.size(); ++i)
    if (gi[i] != 0) gidx[gi[i]].push_back(static_cast<int>(i));
  for (size_t i = 0; i < PI.size(); ++i)
    if (PI[i] != 0 && !mixed.count(PI[i])) pidx[PI[i]].push_back(static_cast<int>(i));
  if (gidx.empty()) return;
  auto centroid = [&](const std::vector<int>& idx) {
    Vec3 c;
    for (int d = 0; d < 3; ++d) {
      double s = 0;
      for (int i : idx) s += V[static_cast<size_t>(i)][d];
      c[d] = s / static_cast<double>(idx.size());
    }
    return c;
  };
  std::vector<Tooth> gt, pr;
  for (const auto& [k, idx] : gidx) {
    Tooth t;
    t.label = G[static_cast<size_t>(idx[0])];
    t.c = centroid(idx);
    for (int d = 0; d < 3; ++d) {
      double s = 0;
      for (int i : idx)
        s += (t.c[d] - V[static_cast<size_t>(i)][d]) * (t.c[d] - V[static_cast<size_t>(i)][d]);
      t.size[d] = std::sqrt(s);
    }
    gt.push_back(t);
  }
  for (const auto& [k, idx] : pidx) {
    Tooth t;
    t.label = P[static_cast<size_t>(idx[0])];
    t.c = centroid(idx);
    pr.push_back(t);
  }
  std::vector<int> match(gt.size(), -1);
  int n_match = 0;
  if (!pr.empty()) {
    std::vector<std::vector<double>> cost(gt.size(), std::vector<double>(pr.size()));
    for (size_t a = 0; a < gt.size(); ++a)
      for (size_t b = 0; b < pr.size(); ++b) cost[a][b] = (gt[a].c - pr[b].c).norm();
    for (auto [a, b] : hungarian_assignment(cost)) match[static_cast<size_t>(a)] = b, ++n_match;
  }
  double tla = 0;
  int tir = 0;
  for (size_t a = 0; a < gt.size(); ++a) {
    const Vec3& s = gt[a].size;
    if (match[a] >= 0) {
      const Tooth& p = pr[static_cast<size_t>(match[a])];
      double q = 0;
      for (int i = 0; i < 3; ++i) q += ((gt[a].c[i] - p.c[i]) / s[i]) * ((gt[a].c[i] - p.c[i]) / s[i]);
      const double d = std::sqrt(q);
      tla += d;
      if (d < 0.5 && gt[a].label == p.label) ++tir;
    } else {
      tla += 5 * std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    }
  }
  res.has_centroid_metrics = true;
  res.tla_official = std::exp(-tla / static_cast<double>(gt.size()));
  res.tir_official = n_match ? static_cast<double>(tir) / n_match : 0.0;
}

}  // namespace

LabelSet read_label_set(const std::filesystem::path& path, int expected_count) {
  return parse_label_set(read_file_text(path), path, expected_count);
}

LabelSet parse_label_set(const std::string& text, const std::filesystem::path& path, int expected_count) {
  LabelSet out;
  if (path.extension() == ".txt") {
    std::istringstream in(text);
    long long v;
    while (in >> v) {
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        throw FormatError(path, "holds a label out of range (" + std::to_string(v) + ")");
      out.labels.push_back(static_cast<int>(v));
    }
    if (!in.eof()) throw FormatError(path, "cannot read labels (not whitespace-separated integers)");
  } else {
    nlohmann::json obj;
    try {
      obj = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw FormatError(path, std::string("cannot read labels (") + e.what() + ")");
    }
    if (obj.is_array()) obj = nlohmann::json{{"labels", obj}};
    if (!obj.is_object()) throw FormatError(path, "expected a JSON object or list");
    std::string key = obj.contains("labels") ? "labels" : (obj.contains("tooth_type") ? "tooth_type" : "");
    if (key.empty()) throw FormatError(path, "no \"labels\" (or \"tooth_type\") array");
    out.tooth_type = key == "tooth_type";
    out.labels = int_array(obj[key], path, key);
    if (obj.contains("instances") && !obj["instances"].is_null()) {
      if (!obj["instances"].is_array() || obj["instances"].size() != out.labels.size())
        throw FormatError(path, "\"instances\" must be a list as long as \"" + key + "\"");
      out.instances = int_array(obj["instances"], path, "instances");
    }
  }
  if (expected_count >= 0 && static_cast<int>(out.labels.size()) != expected_count)
    throw FormatError(path, fmt::format("{} labels but the ground truth has {} vertices", out.labels.size(),
                                        expected_count));
  return out;
}

bool is_label_file(const std::filesystem::path& path) {
  try {
    const auto obj = nlohmann::json::parse(read_file_text(path));
    return obj.is_object() && (obj.contains("labels") || obj.contains("tooth_type"));
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<std::pair<int, int>> hungarian_assignment(const std::vector<std::vector<double>>& cost_in) {
  int n = static_cast<int>(cost_in.size());
  int m = n ? static_cast<int>(cost_in[0].size()) : 0;
  if (n == 0 || m == 0) return {};
  const bool transposed = n > m;
  std::vector<std::vector<double>> cost = cost_in;
  if (transposed) {
    cost.assign(static_cast<size_t>(m), std::vector<double>(static_cast<size_t>(n)));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j)
        cost[static_cast<size_t>(j)][static_cast<size_t>(i)] =
            cost_in[static_cast<size_t>(i)][static_cast<size_t>(j)];
    std::swap(n, m);
  }
  const double kInf = std::numeric_limits<double>::infinity();
  auto at = [](auto& v, int i) -> auto& {
    return v[static_cast<size_t>(i)];
  };
  std::vector<double> u(static_cast<size_t>(n + 1), 0.0), v(static_cast<size_t>(m + 1), 0.0);
  std::vector<int> p(static_cast<size_t>(m + 1), 0), way(static_cast<size_t>(m + 1), 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<size_t>(m + 1), kInf);
    std::vector<char> used(static_cast<size_t>(m + 1), 0);
    while (true) {
      at(used, j0) = 1;
      const int i0 = at(p, j0);
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (!at(used, j)) {
          const double cur = at(at(cost, i0 - 1), j - 1) - at(u, i0) - at(v, j);
          if (cur < at(minv, j)) at(minv, j) = cur, at(way, j) = j0;
          if (at(minv, j) < delta) delta = at(minv, j), j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (at(used, j)) {
          at(u, at(p, j)) += delta;
          at(v, j) -= delta;
        } else {
          at(minv, j) -= delta;
        }
      }
      j0 = j1;
      if (at(p, j0) == 0) break;
    }
    while (true) {
      const int j1 = at(way, j0);
      at(p, j0) = at(p, j1);
      j0 = j1;
      if (j0 == 0) break;
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (int j = 1; j <= m; ++j)
    if (at(p, j) != 0) pairs.emplace_back(at(p, j) - 1, j - 1);
  if (transposed)
    for (auto& pr : pairs) std::swap(pr.first, pr.second);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

SegmentationScore score_segmentation(const LabelSet& gt, const LabelSet& pred, const MetricOptions& options,
                                     const std::vector<Vec3>* vertices) {
  const std::vector<int>& G = gt.labels;
  if (pred.labels.size() != G.size())
    throw InvalidInput(
        fmt::format("the prediction has {} labels but the ground truth {}", pred.labels.size(), G.size()));
  const std::vector<int>& P_raw = pred.labels;
  std::vector<int> P = P_raw;
  if (gt.tooth_type)
    for (int& x : P) x = x ? x % 10 : 0;
  const size_t n = G.size();
  SegmentationScore res;
  {
    size_t eq = 0, inter = 0, uni = 0;
    for (size_t i = 0; i < n; ++i) {
      eq += G[i] == P[i];
      inter += G[i] && P[i];
      uni += G[i] || P[i];
    }
    res.acc = n ? static_cast<double>(eq) / static_cast<double>(n) : 1.0;
    res.binary_iou = uni ? static_cast<double>(inter) / static_cast<double>(uni) : 1.0;
  }
  const auto gg = tooth_groups(G, gt.instances);
  const auto pg = tooth_groups(P_raw, pred.instances);
  std::vector<const std::vector<int>*> gsets, psets;
  for (const auto& [k, s] : gg) gsets.push_back(&s);
  for (const auto& [k, s] : pg) psets.push_back(&s);
  std::vector<int> vp(n, -1);
  for (size_t j = 0; j < psets.size(); ++j)
    for (int i : *psets[j]) vp[static_cast<size_t>(i)] = static_cast<int>(j);
  std::vector<std::vector<double>> iou(gsets.size(), std::vector<double>(psets.size(), 0.0));
  for (size_t a = 0; a < gsets.size(); ++a) {
    std::map<int, int> cnt;
    for (int i : *gsets[a])
      if (vp[static_cast<size_t>(i)] >= 0) ++cnt[vp[static_cast<size_t>(i)]];
    for (const auto& [j, c] : cnt)
      iou[a][static_cast<size_t>(j)] =
          static_cast<double>(c) /
          static_cast<double>(static_cast<int>(gsets[a]->size()) +
                              static_cast<int>(psets[static_cast<size_t>(j)]->size()) - c);
  }
  std::vector<std::pair<int, int>> pairs;
  if (!gsets.empty() && !psets.empty()) {
    auto neg = iou;
    for (auto& row : neg)
      for (double& x : row) x = -x;
    pairs = hungarian_assignment(neg);
  }
  struct Match {
    int a, j;
    double iou;
  };
  std::vector<Match> matches;
  for (auto [a, j] : pairs)
    if (iou[static_cast<size_t>(a)][static_cast<size_t>(j)] >= options.iou_threshold)
      matches.push_back({a, j, iou[static_cast<size_t>(a)][static_cast<size_t>(j)]});
  res.n_gt_teeth = static_cast<int>(gsets.size());
  res.n_pred_teeth = static_cast<int>(psets.size());
  res.matched = static_cast<int>(matches.size());
  res.missed = res.n_gt_teeth - res.matched;
  res.extra = res.n_pred_teeth - res.matched;
  double sum_iou = 0;
  for (const auto& m : matches) sum_iou += m.iou;
  res.tooth_iou = !matches.empty() ? sum_iou / static_cast<double>(matches.size())
                                   : (gsets.empty() && psets.empty() ? 1.0 : 0.0);
  res.tooth_iou_all =
      !gsets.empty() ? sum_iou / static_cast<double>(gsets.size()) : (psets.empty() ? 1.0 : 0.0);
  std::vector<int> glab, plab;
  for (const auto* s : gsets) glab.push_back(majority(G, *s));
  for (const auto* s : psets) plab.push_back(majority(P, *s));
  int ok = 0;
  std::vector<char> gmatched(gsets.size(), 0);
  for (const auto& m : matches) {
    gmatched[static_cast<size_t>(m.a)] = 1;
    const int gl = glab[static_cast<size_t>(m.a)], pl = plab[static_cast<size_t>(m.j)];
    if (gl == pl)
      ++ok;
    else
      res.wrong_id.push_back(fmt::format("{}->{}", gl, pl));
  }
  res.id_rate = !gsets.empty() ? static_cast<double>(ok) / static_cast<double>(gsets.size()) : 1.0;
  for (size_t a = 0; a < gsets.size(); ++a)
    if (!gmatched[a]) res.missed_teeth.push_back(glab[a]);
  // TSA: macro F1 over the tooth labels of GT and prediction.
  {
    std::map<int, long> tp, fp, fn;
    std::set<int> cls;
    for (size_t i = 0; i < n; ++i) {
      const int a = G[i], b = P[i];
      if (a) cls.insert(a);
      if (b) cls.insert(b);
      if (a == b) {
        if (a) ++tp[a];
      } else {
        if (b) ++fp[b];
        if (a) ++fn[a];
      }
    }
    double sum = 0;
    for (int c : cls)
      sum += 2.0 * static_cast<double>(tp[c]) / static_cast<double>(2 * tp[c] + fp[c] + fn[c]);
    res.tsa = cls.empty() ? 1.0 : sum / static_cast<double>(cls.size());
  }
  // Official TSA: instances with more than one label become gum.
  const std::vector<int>& pi = pred.instances ? *pred.instances : P_raw;
  std::set<int> mixed;
  {
    std::unordered_map<int, int> first;
    for (size_t i = 0; i < n; ++i) {
      const int k = pi[i];
      if (!k) continue;
      auto [it, inserted] = first.emplace(k, P[i]);
      if (!inserted && it->second != P[i]) mixed.insert(k);
    }
    size_t agree = 0;
    for (size_t i = 0; i < n; ++i) {
      const bool b = !(mixed.count(pi[i]) || !P[i] || !pi[i]);
      agree += (G[i] != 0) == b;
    }
    res.tsa_official = n ? static_cast<double>(agree) / static_cast<double>(n) : 1.0;
  }
  if (vertices) {
    if (vertices->size() != n)
      throw InvalidInput(fmt::format("the mesh has {} vertices but the labels {}", vertices->size(), n));
    centroid_metrics(*vertices, G, gt.instances, P, pi, mixed, res);
  }
  return res;
}

ScoreSummary summarize(const std::map<std::string, SegmentationScore>& per_scan) {
  ScoreSummary s;
  s.n_scans = static_cast<int>(per_scan.size());
  if (!s.n_scans) return s;
  s.has_centroid_metrics = true;
  for (const auto& [name, r] : per_scan) {
    s.acc += r.acc, s.binary_iou += r.binary_iou, s.tooth_iou += r.tooth_iou,
        s.tooth_iou_all += r.tooth_iou_all;
    s.id_rate += r.id_rate, s.tsa += r.tsa, s.tsa_official += r.tsa_official;
    s.missed += r.missed, s.extra += r.extra;
    s.has_centroid_metrics = s.has_centroid_metrics && r.has_centroid_metrics;
    s.tla_official += r.tla_official, s.tir_official += r.tir_official;
  }
  const double k = s.n_scans;
  s.acc /= k, s.binary_iou /= k, s.tooth_iou /= k, s.tooth_iou_all /= k, s.id_rate /= k, s.tsa /= k;
  s.tsa_official /= k, s.tla_official /= k, s.tir_official /= k;
  return s;
}

std::string format_score_line(const std::string& name, const SegmentationScore& r) {
  std::string s = fmt::format(
      "{:<30} acc={:.4f} bin_iou={:.4f} tooth_iou={:.4f} tooth_iou_all={:.4f} id_rate={:.4f} tsa={:.4f} "
      "tsa_off={:.4f} teeth gt/pred/matched={}/{}/{} missed={} extra={}",
      name, r.acc, r.binary_iou, r.tooth_iou, r.tooth_iou_all, r.id_rate, r.tsa, r.tsa_official, r.n_gt_teeth,
      r.n_pred_teeth, r.matched, r.missed, r.extra);
  if (r.has_centroid_metrics)
    s += fmt::format(" tla_off={:.4f} tir_off={:.4f}", r.tla_official, r.tir_official);
  auto join = [](const auto& v) {
    std::string out;
    for (const auto& x : v) {
      if (!out.empty()) out.push_back(',');
      out.append(fmt::format("{}", x));
    }
    return out;
  };
  if (!r.wrong_id.empty()) s += " wrong_id=" + join(r.wrong_id);
  if (!r.missed_teeth.empty()) s += " missed_teeth=" + join(r.missed_teeth);
  return s;
}

std::string format_summary_line(const ScoreSummary& m) {
  if (!m.n_scans) return "n_scans=0";
  std::string s = fmt::format(
      "n_scans={} mean_tooth_iou={:.4f} id_rate={:.4f} acc={:.4f} binary_iou={:.4f} tsa={:.4f} "
      "tsa_official={:.4f} "
      "tooth_iou_all={:.4f} missed={} extra={}",
      m.n_scans, m.tooth_iou, m.id_rate, m.acc, m.binary_iou, m.tsa, m.tsa_official, m.tooth_iou_all,
      m.missed, m.extra);
  if (m.has_centroid_metrics)
    s += fmt::format(" tla_official={:.4f} tir_official={:.4f}", m.tla_official, m.tir_official);
  return s;
}

}  // namespace orthoset
