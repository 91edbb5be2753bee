// Collision benchmarks against FCL 0.7 on real tooth pairs cut out of the shared scans by their
// labels: neighbouring molars (16-17), central incisors (11-21) and an upper/lower molar pair (16 over
// 46, turned to face each other 0.3 mm apart), at scan resolution and upsampled to 20k and 80k
// triangles per tooth. Queries: overlap, distance, time of first contact (ours; a conservative-
// advancement loop on FCL's distance; FCL's naive scheme: discrete collide() at enough sample times),
// a whole-arch step transition of the upper arch, and one of both arches of a synthetic patient in
// occlusion (neighbours and antagonists, clinical per-step motions). Ends with the markdown tables of
// medians of docs/collision.md.
//
//   cmake --preset bench && cmake --build --preset bench --target bench_collision &&
//   build/bench/bench/bench_collision
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "orthoset/collision/broad_phase.hpp"
#include "orthoset/collision/distance.hpp"
#include "orthoset/collision/overlap.hpp"
#include "orthoset/collision/time_of_contact.hpp"
#include "orthoset/collision/tooth_solids.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/synth/arch_synth.hpp"

#ifdef ORTHOSET_HAVE_FCL
#include "peers/fcl_adapter.hpp"
#endif

namespace {

using namespace orthoset;

constexpr const char* kUpperScan = "iosseg-007-upper";
constexpr const char* kLowerScan = "iosseg-007-lower";
constexpr double kTolerance = 1e-3;  // mm, for every time-of-contact method

std::filesystem::path scans_dir() {
  return std::filesystem::path(ORTHOSET_SHARED_DIR) / "data" / "scans";
}

std::map<int, Mesh> cut_teeth(const std::string& id) {
  const Mesh scan = read_mesh(scans_dir() / (id + ".ply"));
  return cut_by_labels(scan, read_labels(scans_dir() / (id + ".json")).labels);
}

// Upsampling without changing the surface: 1:4 midpoint splits of the whole mesh while they stay
// within `target`, then 1:4 splits of the largest remaining triangles (T-junctions are harmless here).
Mesh upsample(Mesh m, int target) {
  auto split = [&m](size_t f) {
    const Face face = m.faces[f];
    int mid[3];
    for (int k = 0; k < 3; ++k) {
      m.positions.push_back(0.5 * (m.positions[static_cast<size_t>(face[static_cast<size_t>(k)])] +
                                   m.positions[static_cast<size_t>(face[static_cast<size_t>((k + 1) % 3)])]));
      mid[k] = m.num_vertices() - 1;
    }
    m.faces[f] = {mid[0], mid[1], mid[2]};
    m.faces.push_back({face[0], mid[0], mid[2]});
    m.faces.push_back({face[1], mid[1], mid[0]});
    m.faces.push_back({face[2], mid[2], mid[1]});
  };
  while (m.num_faces() * 4 <= target) {
    const size_t n = m.faces.size();
    for (size_t f = 0; f < n; ++f) split(f);
  }
  std::vector<std::pair<double, size_t>> area;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const Face& x = m.faces[f];
    area.emplace_back(
        -(m.positions[static_cast<size_t>(x[1])] - m.positions[static_cast<size_t>(x[0])])
             .cross(m.positions[static_cast<size_t>(x[2])] - m.positions[static_cast<size_t>(x[0])])
             .norm(),
        f);
  }
  std::sort(area.begin(), area.end());
  const size_t extra = static_cast<size_t>(std::max(0, (target - m.num_faces()) / 3));
  for (size_t k = 0; k < extra && k < area.size(); ++k) split(area[k].second);
  return m;
}

Vec3 center_of(const Mesh& m) {
  BoundingBox b;
  for (const Vec3& p : m.positions) b.extend(p);
  return b.center();
}

#ifdef ORTHOSET_HAVE_FCL
using FclModel = fcl_adapter::FclMesh;
std::shared_ptr<FclModel> fcl_model(const Mesh& m) {
  auto model = std::make_shared<FclModel>();
  fcl_adapter::fill(*model, m);
  return model;
}
#endif

// One benchmark case: two meshes (A still at the identity), poses of B for the discrete queries and
// motions for the continuous ones.
struct Case {
  std::string name;  // "molars-full"
  Mesh a, b;
  std::unique_ptr<Bvh> bvh_a, bvh_b;
  std::unique_ptr<Bvh> aabb_a, aabb_b;      // the other bounding volume, for the choice of volume
  std::unique_ptr<Bvh> median_a, median_b;  // OBB trees split at the median (the rule before round 7)
  std::vector<Pose> separated;              // distance queries (B 0.05-1 mm away)
  std::vector<Pose> overlapping;            // overlap queries (B pushed 0.2 mm into A)
  std::vector<std::pair<MovingBody, MovingBody>> motions;  // contact somewhere in (0, 1)
  double motion_speed = 0.0;  // largest point speed of the motions (mm per unit t), for CA and naive
  std::vector<Pose> servo;    // B's poses (A fixed) along the motions before contact, in small steps
#ifdef ORTHOSET_HAVE_FCL
  std::shared_ptr<FclModel> fcl_a, fcl_b;
#endif
};

std::vector<std::unique_ptr<Case>> g_cases;

void make_poses(Case& c, const Pose& base) {
  const Vec3 ca = center_of(c.a), cb = base.apply(center_of(c.b));
  const Vec3 dir = (cb - ca).normalized();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto place = [&](double target) {  // B rotated a little, then moved along dir to distance `target`
    Pose p = base;
    const Eigen::Matrix3d r = rotation_about(Vec3(u(rng), u(rng), u(rng)), u(rng) * 4.0 * M_PI / 180.0);
    p.rotation = r * base.rotation;
    p.translation = cb + r * (base.translation - cb);
    double lo = -8.0, hi = 8.0;
    for (int k = 0; k < 50; ++k) {
      const double mid = 0.5 * (lo + hi);
      Pose q = p;
      q.translation += mid * dir;
      (distance(*c.bvh_a, Pose{}, *c.bvh_b, q).distance > std::max(target, 0.0) ? hi : lo) = mid;
    }
    p.translation += (target >= 0.0 ? hi : hi + target) * dir;
    return p;
  };
  for (int k = 0; k < 16; ++k) c.separated.push_back(place(0.05 + 0.06 * k));
  for (int k = 0; k < 16; ++k) c.overlapping.push_back(place(-0.2));
  // Motions: B starts 0.5-1.5 mm away and comes in by 2 mm with a 3° rotation about a pivot 10 mm
  // off its centre; A also moves a little.
  const Bvh& a = *c.bvh_a;
  const Bvh& b = *c.bvh_b;
  for (int k = 0; k < 8; ++k) {
    const Pose start = place(0.5 + 0.15 * k);
    MovingBody ma{&a, {}, {}}, mb{&b, start, {}};
    mb.motion.translation = -2.0 * dir + 0.3 * Vec3(u(rng), u(rng), u(rng));
    mb.motion.axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    mb.motion.angle_deg = 3.0;
    mb.motion.pivot = start.apply(center_of(c.b)) + 10.0 * mb.motion.axis.unitOrthogonal();
    ma.motion.translation = 0.2 * Vec3(u(rng), u(rng), u(rng));
    ma.motion.axis = Vec3::UnitZ();
    ma.motion.angle_deg = 1.0;
    ma.motion.pivot = ca;
    c.motions.emplace_back(ma, mb);
    // Servo trajectory: A at rest, B along its motion up to 90% of its time of contact, 100 steps.
    const MovingBody still{&a, {}, {}};
    const ContactResult hit = time_of_contact(still, mb, {.tolerance = kTolerance});
    const double end = 0.9 * (hit.hit ? hit.toi : 1.0);
    for (int s = 0; s < 100; ++s) c.servo.push_back(pose_at(mb.motion, mb.start, end * s / 99.0));
    // Global speed bound for CA / naive: |T| + ω·max distance of the body's vertices from its axis.
    double speed = 0.0;
    for (const MovingBody* body : {&ma, &mb}) {
      const MotionBound m = motion_bound(body->motion, body->start);
      double rho = 0.0;
      for (const Vec3& v : body->bvh->vertices()) rho = std::max(rho, m.rho(v));
      speed += m.translation_norm + m.omega * rho;
    }
    c.motion_speed = std::max(c.motion_speed, speed);
  }
}

void add_case(const std::string& name, const Mesh& a, const Mesh& b, const Pose& base) {
  auto c = std::make_unique<Case>();
  c->name = name;
  c->a = a;
  c->b = b;
  c->bvh_a = std::make_unique<Bvh>(c->a);
  c->bvh_b = std::make_unique<Bvh>(c->b);
  c->aabb_a = std::make_unique<Bvh>(c->a, BvhOptions{.volume = BoundingVolume::kAabb, .leaf_size = 2});
  c->aabb_b = std::make_unique<Bvh>(c->b, BvhOptions{.volume = BoundingVolume::kAabb, .leaf_size = 2});
  c->median_a = std::make_unique<Bvh>(c->a, BvhOptions{.split = BvhSplit::kMedian});
  c->median_b = std::make_unique<Bvh>(c->b, BvhOptions{.split = BvhSplit::kMedian});
  make_poses(*c, base);
#ifdef ORTHOSET_HAVE_FCL
  c->fcl_a = fcl_model(c->a);
  c->fcl_b = fcl_model(c->b);
#endif
  g_cases.push_back(std::move(c));
}

// Upper molar 16 and lower molar 46 facing each other along the upper's occlusal axis (from gum to
// crown, estimated as the crown-minus-arch centre direction is not needed: the scans' occlusal axis
// is +y for this source), the lower turned by 180° and placed 0.3 mm away.
Pose antagonist_pose(const Mesh& upper, const Mesh& lower) {
  const Vec3 occlusal = Vec3::UnitY();
  Pose p;
  p.rotation = rotation_about(Vec3::UnitX(), M_PI);
  const Bvh bu(upper), bl(lower);
  const Vec3 cu = center_of(upper), cl = center_of(lower);
  double lo = 0.0, hi = 30.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    Pose q = p;
    q.translation = cu - p.rotation * cl + mid * occlusal;
    (distance(bu, Pose{}, bl, q).distance > 0.3 ? hi : lo) = mid;
  }
  p.translation = cu - p.rotation * cl + hi * occlusal;
  return p;
}

// ORTHOSET_BENCH_CASES="incisors-20k,molars-full" builds only those cases (the setup of all nine
// takes most of a filtered run on the loaded machine); unset: all.
bool case_wanted(const std::string& name) {
  const char* only = std::getenv("ORTHOSET_BENCH_CASES");
  if (!only || !*only) return true;
  const std::string list = std::string(",") + only + ",";
  return list.find("," + name + ",") != std::string::npos;
}

void setup_cases() {
  auto upper = cut_teeth(kUpperScan);
  auto lower = cut_teeth(kLowerScan);
  const Pose molar_antagonist = antagonist_pose(upper.at(16), lower.at(46));
  for (const auto& [label, target] :
       std::vector<std::pair<std::string, int>>{{"full", 0}, {"20k", 20000}, {"80k", 80000}}) {
    auto res = [&](const Mesh& m) { return target > 0 ? upsample(m, target) : m; };
    if (case_wanted("molars-" + label))
      add_case("molars-" + label, res(upper.at(16)), res(upper.at(17)), Pose{});
    if (case_wanted("incisors-" + label))
      add_case("incisors-" + label, res(upper.at(11)), res(upper.at(21)), Pose{});
    if (case_wanted("antagonists-" + label))
      add_case("antagonists-" + label, res(upper.at(16)), res(lower.at(46)), molar_antagonist);
  }
}

// ---- the measured queries ----------------------------------------------------------------------

void BM_Distance(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        distance(*c->bvh_a, Pose{}, *c->bvh_b, c->separated[k++ % c->separated.size()]).distance);
  }
  double tests = 0.0;  // node-pair bounds per query, over the poses
  for (const Pose& p : c->separated) tests += distance(*c->bvh_a, Pose{}, *c->bvh_b, p).node_tests;
  state.counters["node_tests"] = tests / static_cast<double>(c->separated.size());
}

// The servo loop's queries: consecutive poses along an approach, cold (no cache) and warm (the
// coherence cache carried from the previous query, reset when the trajectory starts over).
void BM_DistanceServo(benchmark::State& state, const Case* c, bool warm) {
  size_t k = 0;
  DistanceCache cache;
  for (auto _ : state) {
    if (k % c->servo.size() == 0) cache = {};
    benchmark::DoNotOptimize(distance(*c->bvh_a, Pose{}, *c->bvh_b, c->servo[k++ % c->servo.size()],
                                      {.cache = warm ? &cache : nullptr})
                                 .distance);
  }
}

void BM_Overlap(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        overlap(*c->bvh_a, Pose{}, *c->bvh_b, c->overlapping[k++ % c->overlapping.size()]).overlapping);
  }
  double nodes = 0.0, tris = 0.0;  // node-pair bounds and triangle-pair tests per query, over the poses
  for (const Pose& p : c->overlapping) {
    const OverlapResult r = overlap(*c->bvh_a, Pose{}, *c->bvh_b, p);
    nodes += r.node_tests;
    tris += r.triangle_tests;
  }
  state.counters["node_tests"] = nodes / static_cast<double>(c->overlapping.size());
  state.counters["tri_tests"] = tris / static_cast<double>(c->overlapping.size());
}

void BM_TimeOfContact(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    const auto& [a, b] = c->motions[k++ % c->motions.size()];
    benchmark::DoNotOptimize(time_of_contact(a, b, {.tolerance = kTolerance}).toi);
  }
  double events = 0.0;  // node-pair events per query, over the motions
  for (const auto& [a, b] : c->motions) events += time_of_contact(a, b, {.tolerance = kTolerance}).iterations;
  state.counters["events"] = events / static_cast<double>(c->motions.size());
}

// The previous method (one traversal per advancement step), for the comparison in the same run.
void BM_TimeOfContactAdvancement(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    const auto& [a, b] = c->motions[k++ % c->motions.size()];
    benchmark::DoNotOptimize(
        time_of_contact(a, b, {.tolerance = kTolerance, .method = ContactMethod::kAdvancement}).toi);
  }
}

// The OBB trees split at the median (BvhSplit::kMedian), for the comparison in the same run.
void BM_DistanceMedian(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        distance(*c->median_a, Pose{}, *c->median_b, c->separated[k++ % c->separated.size()]).distance);
  }
  double tests = 0.0;
  for (const Pose& p : c->separated) tests += distance(*c->median_a, Pose{}, *c->median_b, p).node_tests;
  state.counters["node_tests"] = tests / static_cast<double>(c->separated.size());
}

void BM_TimeOfContactMedian(benchmark::State& state, const Case* c) {
  const auto on_median = [&](std::pair<MovingBody, MovingBody> m) {
    m.first.bvh = c->median_a.get();
    m.second.bvh = c->median_b.get();
    return m;
  };
  size_t k = 0;
  for (auto _ : state) {
    const auto [a, b] = on_median(c->motions[k++ % c->motions.size()]);
    benchmark::DoNotOptimize(time_of_contact(a, b, {.tolerance = kTolerance}).toi);
  }
  double events = 0.0;
  for (const auto& m : c->motions) {
    const auto [a, b] = on_median(m);
    events += time_of_contact(a, b, {.tolerance = kTolerance}).iterations;
  }
  state.counters["events"] = events / static_cast<double>(c->motions.size());
}

// Building tooth A's hierarchy (once per segmentation), with either split rule.
void BM_Build(benchmark::State& state, const Case* c, BvhSplit split) {
  for (auto _ : state) {
    const Bvh bvh(c->a, {.split = split});
    benchmark::DoNotOptimize(bvh.root().radius);
  }
}

void BM_DistanceAabb(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        distance(*c->aabb_a, Pose{}, *c->aabb_b, c->separated[k++ % c->separated.size()]).distance);
  }
}

void BM_TimeOfContactAabb(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    auto [a, b] = c->motions[k++ % c->motions.size()];
    a.bvh = c->aabb_a.get();
    b.bvh = c->aabb_b.get();
    benchmark::DoNotOptimize(time_of_contact(a, b, {.tolerance = kTolerance}).toi);
  }
}

#ifdef ORTHOSET_HAVE_FCL
void BM_FclDistance(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        fcl_adapter::distance(*c->fcl_a, Pose{}, *c->fcl_b, c->separated[k++ % c->separated.size()]));
}

void BM_FclDistanceServo(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        fcl_adapter::distance(*c->fcl_a, Pose{}, *c->fcl_b, c->servo[k++ % c->servo.size()]));
}

void BM_FclOverlap(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        fcl_adapter::collide(*c->fcl_a, Pose{}, *c->fcl_b, c->overlapping[k++ % c->overlapping.size()]));
}

// Conservative advancement on FCL's distance with the sound global bound: Δt = (d − gap) / speed.
void BM_FclConservativeAdvancement(benchmark::State& state, const Case* c) {
  size_t k = 0;
  for (auto _ : state) {
    const auto& [a, b] = c->motions[k++ % c->motions.size()];
    double t = 0.0;
    while (t < 1.0) {
      const double d = fcl_adapter::distance(*c->fcl_a, pose_at(a.motion, a.start, t), *c->fcl_b,
                                             pose_at(b.motion, b.start, t));
      if (d <= kTolerance) break;
      t += d / c->motion_speed;
    }
    benchmark::DoNotOptimize(t);
  }
}

// FCL's naive scheme: discrete collide() at n equally spaced times, n such that no point moves more
// than the tolerance between two samples (so a contact deeper than the tolerance is not stepped over).
void BM_FclNaive(benchmark::State& state, const Case* c) {
  const int n = static_cast<int>(std::ceil(c->motion_speed / kTolerance));
  state.counters["samples"] = n;
  size_t k = 0;
  for (auto _ : state) {
    const auto& [a, b] = c->motions[k++ % c->motions.size()];
    double hit = 1.0;
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      if (fcl_adapter::collide(*c->fcl_a, pose_at(a.motion, a.start, t), *c->fcl_b,
                               pose_at(b.motion, b.start, t))) {
        hit = t;
        break;
      }
    }
    benchmark::DoNotOptimize(hit);
  }
}
#endif

// ---- whole arch ---------------------------------------------------------------------------------

struct Arch {
  std::vector<Mesh> meshes;
  std::vector<std::unique_ptr<Bvh>> bvhs;
  std::vector<std::vector<MovingBody>> steps;  // one step transition per entry
};
std::map<std::string, std::unique_ptr<Arch>> g_arches;

// All teeth of the upper scan, each shrunk by 3% about its centre to leave room between neighbours
// (the scans have them touching), with random step motions of up to 0.25 mm and 2° (clinical limits
// per aligner step) about the tooth centre.
void setup_arch(const std::string& label, int target) {
  auto arch = std::make_unique<Arch>();
  for (auto& [fdi, m] : cut_teeth(kUpperScan)) {
    Mesh t = target > 0 ? upsample(m, target) : m;
    const Vec3 c = center_of(t);
    for (Vec3& p : t.positions) p = c + 0.97 * (p - c);
    arch->meshes.push_back(std::move(t));
  }
  for (const Mesh& m : arch->meshes) arch->bvhs.push_back(std::make_unique<Bvh>(m));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 8; ++s) {
    std::vector<MovingBody> step;
    for (size_t i = 0; i < arch->meshes.size(); ++i) {
      MovingBody b{arch->bvhs[i].get(), {}, {}};
      b.motion.translation = 0.25 * Vec3(u(rng), u(rng), u(rng)).normalized();
      b.motion.axis = Vec3(u(rng), u(rng), u(rng)).normalized();
      b.motion.angle_deg = 2.0 * u(rng);
      b.motion.pivot = center_of(arch->meshes[i]);
      step.push_back(b);
    }
    arch->steps.push_back(std::move(step));
  }
  g_arches[label] = std::move(arch);
}

// Both arches of one synthetic patient in occlusion (`orthoset synth --jaw both`, default options:
// 14 teeth per arch, ~100k vertices per arch; upper and lower crowns touch by construction), every
// tooth shrunk by 3% about its centre like the upper arch above (the synthetic contacts are tight),
// and every tooth moved by a full per-step clinical motion: 0.25 mm in a random direction and 2°
// about a random axis through its centre (older default staging limits,
// ../shared/reference/clinical-conventions.md). All 28 teeth in one arch_contacts call: neighbours
// and antagonists (and any other pair) come from the broad phase.
int g_occlusion_upper = 0;  // the first g_occlusion_upper bodies are the upper teeth
void setup_occlusion() {
  const SynthOcclusion occ = synthesize_occlusion(SynthOptions{});
  auto arch = std::make_unique<Arch>();
  for (const SynthArch* s : {&occ.upper, &occ.lower}) {
    for (auto& [fdi, m] : cut_by_labels(s->mesh, s->labels.labels)) {
      Mesh t = m;
      const Vec3 c = center_of(t);
      for (Vec3& p : t.positions) p = c + 0.97 * (p - c);
      arch->meshes.push_back(std::move(t));
    }
    if (s == &occ.upper) g_occlusion_upper = static_cast<int>(arch->meshes.size());
  }
  for (const Mesh& m : arch->meshes) arch->bvhs.push_back(std::make_unique<Bvh>(m));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto direction = [&] {
    Vec3 v;
    do v = Vec3(u(rng), u(rng), u(rng));
    while (v.squaredNorm() > 1.0 || v.squaredNorm() < 1e-4);
    return Vec3(v.normalized());
  };
  for (int s = 0; s < 8; ++s) {
    std::vector<MovingBody> step;
    for (size_t i = 0; i < arch->meshes.size(); ++i) {
      MovingBody b{arch->bvhs[i].get(), {}, {}};
      b.motion.translation = 0.25 * direction();
      b.motion.axis = direction();
      b.motion.angle_deg = 2.0;
      b.motion.pivot = center_of(arch->meshes[i]);
      step.push_back(b);
    }
    arch->steps.push_back(std::move(step));
  }
  g_arches["both-arches"] = std::move(arch);
}

void BM_ArchStep(benchmark::State& state, const Arch* arch) {
  ArchContacts out;
  size_t k = 0;
  for (auto _ : state) {
    arch_contacts(arch->steps[k++ % arch->steps.size()], {.tolerance = kTolerance}, out);
    benchmark::DoNotOptimize(out.first);
  }
  state.counters["pairs"] = static_cast<double>(out.pairs.size());
  state.counters["hits"] = static_cast<double>(out.num_hits);
}

// Collects medians for the table at the end.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> median_us;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        // CPU time of the measuring thread for single-threaded queries (robust against other jobs on
        // a shared machine); wall time for the parallel arch step (UseRealTime).
        double t = r.run_name.function_name.rfind("arch-step", 0) == 0 ? r.GetAdjustedRealTime()
                                                                       : r.GetAdjustedCPUTime();
        switch (r.time_unit) {
          case benchmark::kNanosecond:
            t *= 1e-3;
            break;
          case benchmark::kMillisecond:
            t *= 1e3;
            break;
          case benchmark::kSecond:
            t *= 1e6;
            break;
          default:
            break;
        }
        median_us[r.run_name.function_name] = t;
        // counters under "family/#counter/case" (e.g. distance/ours/#node_tests/molars-20k)
        const std::string& name = r.run_name.function_name;
        const size_t slash = name.rfind('/');
        if (slash != std::string::npos)
          for (const auto& [counter, value] : r.counters)
            median_us[name.substr(0, slash + 1) + "#" + counter + name.substr(slash)] = value;
        if (r.run_name.function_name.rfind("arch-step", 0) == 0)
          median_us[r.run_name.function_name + "/cpu"] = t / r.GetAdjustedRealTime() * r.GetAdjustedCPUTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  std::string reps = "--benchmark_repetitions=5", agg = "--benchmark_report_aggregates_only=true",
              min_time = "--benchmark_min_time=0.05";
  bool has_reps = false;
  for (int i = 1; i < argc; ++i) has_reps |= std::string(argv[i]).rfind("--benchmark_repetitions", 0) == 0;
  if (!has_reps) {
    args.push_back(reps.data());
    args.push_back(agg.data());
    args.push_back(min_time.data());
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (!std::filesystem::is_directory(scans_dir())) {
    std::fprintf(stderr, "bench_collision: %s is absent; nothing to measure.\n", scans_dir().c_str());
    return 0;
  }
  setup_cases();
  // the arches (the synthetic occlusion takes ~15 s to build): only when their benchmark may run
  bool arch_filtered_out = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--benchmark_filter=", 0) == 0) arch_filtered_out = arg.find("arch") == std::string::npos;
  }
  if (!arch_filtered_out) {
    setup_arch("full", 0);
    setup_arch("20k", 20000);
    setup_occlusion();
  }
  for (const auto& c : g_cases) {
    const Case* p = c.get();
    benchmark::RegisterBenchmark(("overlap/ours/" + c->name).c_str(), BM_Overlap, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("distance/ours/" + c->name).c_str(), BM_Distance, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("servo-cold/ours/" + c->name).c_str(), BM_DistanceServo, p, false)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("servo-warm/ours/" + c->name).c_str(), BM_DistanceServo, p, true)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("toi/ours/" + c->name).c_str(), BM_TimeOfContact, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("toi/ours-advancement/" + c->name).c_str(), BM_TimeOfContactAdvancement, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("distance/ours-median/" + c->name).c_str(), BM_DistanceMedian, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("toi/ours-median/" + c->name).c_str(), BM_TimeOfContactMedian, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("build/ours/" + c->name).c_str(), BM_Build, p, BvhSplit::kSurfaceArea)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("build/ours-median/" + c->name).c_str(), BM_Build, p, BvhSplit::kMedian)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("distance/ours-aabb/" + c->name).c_str(), BM_DistanceAabb, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("toi/ours-aabb/" + c->name).c_str(), BM_TimeOfContactAabb, p)
        ->Unit(benchmark::kMicrosecond);
#ifdef ORTHOSET_HAVE_FCL
    benchmark::RegisterBenchmark(("overlap/fcl/" + c->name).c_str(), BM_FclOverlap, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("distance/fcl/" + c->name).c_str(), BM_FclDistance, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("servo/fcl/" + c->name).c_str(), BM_FclDistanceServo, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("toi/fcl-ca/" + c->name).c_str(), BM_FclConservativeAdvancement, p)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("toi/fcl-naive/" + c->name).c_str(), BM_FclNaive, p)
        ->Unit(benchmark::kMicrosecond);
#endif
  }
  for (const auto& [label, arch] : g_arches)
    benchmark::RegisterBenchmark(("arch-step/ours/" + label).c_str(), BM_ArchStep, arch.get())
        ->Unit(benchmark::kMicrosecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  auto get = [&](const std::string& k) {
    const auto it = reporter.median_us.find(k);
    return it == reporter.median_us.end() ? -1.0 : it->second;
  };
  // Per-case tables: each column the median of a benchmark (µs), a ratio of two medians, or a counter.
  struct Column {
    std::string head;
    std::string num, den = {};  // benchmark names without the case; den: the column is num / den
    int digits = 1;
    bool counter = false;  // num is "benchmark#counter"
  };
  auto table = [&](const std::vector<Column>& cols) {
    std::printf("\n| case | tris A/B |");
    for (const Column& col : cols) std::printf(" %s |", col.head.c_str());
    std::printf("\n|---|---|");
    for (size_t k = 0; k < cols.size(); ++k) std::printf("---|");
    std::printf("\n");
    for (const auto& c : g_cases) {
      std::printf("| %s | %d/%d |", c->name.c_str(), c->a.num_faces(), c->b.num_faces());
      for (const Column& col : cols) {
        const double v = get(col.num + c->name);
        if (col.counter) {
          std::printf(" %.0f |", v);
        } else if (col.den.empty()) {
          std::printf(" %.*f µs |", col.digits, v);
        } else {
          const double d = get(col.den + c->name);
          std::printf(" %.*fx |", col.digits, v > 0 && d > 0 ? v / d : -1.0);
        }
      }
      std::printf("\n");
    }
  };
  table({{"overlap ours", "overlap/ours/"},
         {"overlap FCL", "overlap/fcl/"},
         {"ratio", "overlap/fcl/", "overlap/ours/"},
         {"distance ours", "distance/ours/"},
         {"distance FCL", "distance/fcl/"},
         {"ratio", "distance/fcl/", "distance/ours/"},
         {"TOI ours", "toi/ours/"},
         {"TOI CA on FCL", "toi/fcl-ca/"},
         {"ratio", "toi/fcl-ca/", "toi/ours/"},
         {"TOI FCL naive", "toi/fcl-naive/", {}, 0},
         {"ratio", "toi/fcl-naive/", "toi/ours/", 0}});
  table({{"distance node tests per query", "distance/ours/#node_tests/", {}, 0, true},
         {"TOI events per query", "toi/ours/#events/", {}, 0, true}});
  table({{"servo distance FCL", "servo/fcl/"},
         {"ours cold", "servo-cold/ours/"},
         {"ratio", "servo/fcl/", "servo-cold/ours/"},
         {"ours warm (cache)", "servo-warm/ours/"},
         {"ratio", "servo/fcl/", "servo-warm/ours/"}});
  table({{"TOI events (default)", "toi/ours/"},
         {"TOI advancement (previous)", "toi/ours-advancement/"},
         {"speed-up", "toi/ours-advancement/", "toi/ours/"},
         {"TOI CA on FCL", "toi/fcl-ca/"},
         {"ratio events", "toi/fcl-ca/", "toi/ours/"}});
  table({{"distance SAH split", "distance/ours/"},
         {"distance median split (previous)", "distance/ours-median/"},
         {"speed-up", "distance/ours-median/", "distance/ours/", 2},
         {"node tests SAH", "distance/ours/#node_tests/", {}, 0, true},
         {"node tests median", "distance/ours-median/#node_tests/", {}, 0, true},
         {"TOI SAH split", "toi/ours/"},
         {"TOI median split", "toi/ours-median/"},
         {"speed-up", "toi/ours-median/", "toi/ours/", 2},
         {"events SAH", "toi/ours/#events/", {}, 0, true},
         {"events median", "toi/ours-median/#events/", {}, 0, true},
         {"build SAH", "build/ours/", {}, 0},
         {"build median", "build/ours-median/", {}, 0}});
  table({{"distance OBB", "distance/ours/"},
         {"distance AABB", "distance/ours-aabb/"},
         {"TOI OBB", "toi/ours/"},
         {"TOI AABB", "toi/ours-aabb/"}});
  std::printf(
      "\n| arch step | teeth | triangles per tooth (mean) | pairs (within arch / upper x lower) | hits | "
      "wall | CPU (all threads) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& [label, arch] : g_arches) {
    size_t tris = 0;
    for (const Mesh& m : arch->meshes) tris += static_cast<size_t>(m.num_faces());
    // pair counts and hits of the first step (the broad phase's pairs vary a little between steps)
    ArchContacts out;
    arch_contacts(arch->steps[0], {.tolerance = kTolerance}, out);
    const int split = label == "both-arches" ? g_occlusion_upper : static_cast<int>(arch->meshes.size());
    int across = 0, at_start = 0;
    for (size_t k = 0; k < out.pairs.size(); ++k) {
      across += out.pairs[k].a < split && out.pairs[k].b >= split;
      at_start += out.results[k].at_start;
    }
    std::printf("| %s | %zu | %zu | %zu (%zu / %d) | %d (%d at t = 0) | %.2f ms | %.2f ms |\n", label.c_str(),
                arch->meshes.size(), tris / arch->meshes.size(), out.pairs.size(),
                out.pairs.size() - static_cast<size_t>(across), across, out.num_hits, at_start,
                1e-3 * get("arch-step/ours/" + label), 1e-3 * get("arch-step/ours/" + label + "/cpu"));
  }
  return 0;
}
