// The grasp search (see grasp_search.hpp; the determinism contract is in planner.hpp).
#include "grasp_search.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/core/random.hpp"
#include "graspsynth/geometry/primitives.hpp"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <thread>

namespace graspsynth::planner {
namespace ob = ompl::base;
namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Evaluator options for this mesh: a shape wholly inside the object is only detectable (by
// ray parity) when every part of the mesh is closed; the table unless a plane is given.
EvaluatorOptions evaluatorOptionsFor(const geometry::TriangleMesh& mesh, const PlanOptions& plan) {
  EvaluatorOptions options = plan.evaluator;
  const geometry::MeshTopology topology = geometry::analyzeTopology(mesh);
  bool all_closed = topology.parts > 0;
  for (bool c : topology.part_closed) all_closed = all_closed && c;
  if (!all_closed) options.reject_inside = false;
  if (!options.support_plane && plan.table_up)
    options.support_plane = planeBelow(mesh, plan.table_up->normalized());
  return options;
}

// min_friction ranks smaller first; every other metric larger first.
bool lowerIsBetter(quality::Metric m) {
  const quality::MetricInfo* info = quality::findMetric(quality::metricName(m));
  return info && info->lower_is_better;
}

std::string percent(long part, long whole) {
  return std::to_string(whole > 0 ? (100 * part + whole / 2) / whole : 0) + " %";
}

// Frees two OMPL states however the scope is left.
struct StatePair {
  ob::StateSpace& space;
  ob::State* a;
  ob::State* b;
  explicit StatePair(ob::StateSpace& s) : space(s), a(s.allocState()), b(s.allocState()) {}
  ~StatePair() {
    space.freeState(a);
    space.freeState(b);
  }
  StatePair(const StatePair&) = delete;
  StatePair& operator=(const StatePair&) = delete;
};

// Runs `work` on `threads` threads (one of them the caller). An exception inside a worker
// (std::bad_alloc, say) sets `failed`, which the work polls to stop early, and is rethrown on the
// calling thread once every worker has joined.
void onThreads(int threads, std::atomic<bool>& failed, const std::function<void()>& work) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  auto worker = [&](int t) {
    try {
      work();
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

GraspSearch::GraspSearch(const Hand& hand, const geometry::TriangleMesh& mesh, const PlanOptions& options)
    : hand_(hand),
      options_(options),
      symmetry_rotations_(hand.config().symmetry.rotations()),
      t0_(std::chrono::steady_clock::now()),
      mass_(geometry::computeMassProperties(mesh)),
      evaluator_options_(evaluatorOptionsFor(mesh, options)),
      object_(mesh) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  result_.center_of_mass = mass_.center_of_mass;
  result_.max_radius = mass_.max_radius;
  result_.mass_properties_from = mass_.from;
  if (!options.obstacles.empty()) {
    const geometry::TriangleMesh scene = geometry::concatenate(options.obstacles);
    obstacles_.emplace(scene);
    scene_shape_ = geometry::Shape::mesh(scene);
    if (object_.collides(*scene_shape_, Eigen::Isometry3d::Identity()))
      result_.notes.push_back("the obstacles touch or intersect the object where it rests: a retreat is "
                              "free only once the object has left them");
  }
  evaluator_.emplace(hand, object_, mass_.center_of_mass, mass_.max_radius,
                     evaluator_options_, obstacles_ ? &*obstacles_ : nullptr);
  if (hand.hasProxies()) {
    EvaluatorOptions exact = evaluator_options_;
    exact.exact_shapes = true;
    exact_evaluator_.emplace(hand, object_, mass_.center_of_mass, mass_.max_radius, exact,
                             obstacles_ ? &*obstacles_ : nullptr);
  }
  result_.wrench_options = evaluator_->wrenchOptions();
  result_.support_plane = evaluator_->options().support_plane;
  result_.grip_force = options.evaluator.grip_force > 0 ? options.evaluator.grip_force : hand.config().grip_force;
  if (options.mass) {
    result_.mass = *options.mass;
    result_.mass_from = "mass";
  } else {
    result_.mass = options.density.value_or(kDefaultDensity) * mass_.volume;
    result_.mass_from = options.density ? "density" : "default_density";
  }
  result_.density = mass_.volume > 0 ? result_.mass / mass_.volume : 0.0;

  geometry::SamplingOptions so;
  so.count = options.surface_samples;
  so.seed = deriveSeed(options.seed, 0xFFFFFFFF00005A17ull);  // beyond every batch index
  pool_ = geometry::sampleSurface(mesh, so);
  ctx_.emplace(SamplerContext{hand, object_, pool_, options, {}, {}, {}});
  coneSubsets(*ctx_);
  if (options.approach_cone) {
    const long n = static_cast<long>(pool_.points.cols());
    result_.notes.push_back(
        "approach_cone: of " + std::to_string(n) + " surface samples " +
        percent(static_cast<long>(ctx_->normal_points.size()), n) + " are approached along their normal inside the cone, " +
        percent(static_cast<long>(ctx_->antipodal_points.size()), n) + " admit a jaw closing across them, " +
        percent(static_cast<long>(ctx_->facing_points.size()), n) + " face the cone (the sampler draws only from these)");
  }

  // OMPL configuration space: SE(3) x R^n.
  const auto [lo, hi] = geometry::boundingBox(mesh);
  const double margin = hand.reach() + hand.config().pregrasp_distance + 0.05;
  auto se3 = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds pb(3);
  for (int i = 0; i < 3; ++i) {
    pb.setLow(i, lo[i] - margin);
    pb.setHigh(i, hi[i] + margin);
  }
  se3->setBounds(pb);
  auto rn = std::make_shared<ob::RealVectorStateSpace>(hand.dof());
  ob::RealVectorBounds jb(hand.dof());
  const Eigen::VectorXd jl = hand.actuatedLower(), ju = hand.actuatedUpper();
  for (int i = 0; i < hand.dof(); ++i) {
    jb.setLow(i, jl[i]);
    jb.setHigh(i, ju[i]);
  }
  rn->setBounds(jb);
  space_ = std::make_shared<ob::CompoundStateSpace>();
  space_->addSubspace(se3, 1.0);
  space_->addSubspace(rn, 1.0);
  space_->lock();
  si_ = std::make_shared<ob::SpaceInformation>(space_);
  const GraspEvaluator* evaluator = &*evaluator_;
  const int dof = hand.dof();
  si_->setStateValidityChecker([evaluator, dof](const ob::State* s) {
    return !evaluator->collides(statePose(s), stateJoints(s, dof));
  });
  si_->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si_));
  // About 2 mm between motion checks.
  si_->setStateValidityCheckingResolution(std::min(0.5, 0.002 / std::max(1e-6, space_->getMaximumExtent())));
  si_->setup();

  const long B = options.batch_size;
  total_batches_ = (options.max_candidates + B - 1) / B;
  result_.setup_time_s = elapsed();
}

double GraspSearch::elapsed() const { return secondsSince(t0_); }

bool GraspSearch::farFromAll(const std::vector<Eigen::Isometry3d>& chosen, const Eigen::Isometry3d& X,
                             double distance) const {
  for (const Eigen::Isometry3d& c : chosen)
    if (poseCloserThan(c, X, options_.rotation_weight, symmetry_rotations_, distance)) return false;
  return true;
}

bool GraspSearch::retreatIsFree(const GraspCandidate& g) const {
  if (!obstacles_) return true;
  const double length = hand_.config().pregrasp_distance;
  const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.002)));
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d shift = (length * k / steps) * g.retreat_direction;
    if (evaluator_->hitsObstacle(Eigen::Translation3d(shift) * g.X_object_tcp, g.grasp_joints)) return false;
    // The object moved by `shift` against the scene = the scene moved by -shift against it.
    if (object_.collides(*scene_shape_, Eigen::Isometry3d(Eigen::Translation3d(-shift)))) return false;
  }
  return true;
}

GraspSearch::BatchResult GraspSearch::runBatch(long b, const std::vector<Eigen::Isometry3d>& elites,
                                               ob::State* state, ob::State* elite_state) const {
  const long B = options_.batch_size;
  const long n = std::min(B, options_.max_candidates - b * B);
  SurfaceGraspSampler sampler(space_.get(), *ctx_, deriveSeed(options_.seed, static_cast<std::uint64_t>(b)));
  BatchResult br;  // filled locally: neighbouring batches are written by other threads
  for (long k = 0; k < n; ++k) {
    // A candidate is the first of up to sample_attempts drawn states whose open hand is
    // collision-free (OMPL's valid-state-sampler pattern), else an open-hand collision.
    const bool refine = !elites.empty() && sampler.random().uniform01() < options_.refine_fraction;
    bool valid = false;
    GraspEvaluator::Hit hit = GraspEvaluator::Hit::None;
    for (int attempt = 0; attempt < options_.sample_attempts && !valid; ++attempt) {
      auto t_phase = std::chrono::steady_clock::now();
      if (refine) {
        const auto e = static_cast<size_t>(sampler.random().uniformInt(0, static_cast<long>(elites.size()) - 1));
        setState(elite_state, elites[e], hand_.openJoints());
        sampler.sampleUniformNear(state, elite_state, options_.refine_distance);
      } else {
        sampler.sampleUniform(state);
      }
      br.times.sampling_s += secondsSince(t_phase);
      t_phase = std::chrono::steady_clock::now();
      // The validity checker's test, with its reason (obstacles after closing when the hand
      // re-centres: the open hand is checked at the grasp pose it ends at).
      hit = evaluator_->hit(statePose(state), stateJoints(state, hand_.dof()), !evaluator_->recentres());
      valid = hit == GraspEvaluator::Hit::None;
      br.times.collision_s += secondsSince(t_phase);
    }
    ++br.evaluated;
    if (!valid) {
      const CandidateStatus status = hit == GraspEvaluator::Hit::Object  ? CandidateStatus::OpenHandCollides
                                     : hit == GraspEvaluator::Hit::Plane ? CandidateStatus::OpenHandHitsPlane
                                                                         : CandidateStatus::OpenHandHitsObstacle;
      ++br.counts[status];
      if (options_.negative_samples > 0) {
        GraspCandidate c;
        c.status = status;
        c.X_object_tcp = statePose(state);
        c.pregrasp_joints = c.grasp_joints = hand_.openJoints();
        offerNegative(br.negatives, b * B + k, c);
      }
      continue;
    }
    const auto t_phase = std::chrono::steady_clock::now();
    GraspCandidate c = evaluator_->evaluate(statePose(state), false);
    br.times.closing_s += secondsSince(t_phase) - c.quality_s;
    br.times.quality_s += c.quality_s;
    ++br.counts[c.status];
    if (c.forceClosure())
      br.fc.push_back({std::move(c), b * B + k, elapsed()});
    else if (options_.negative_samples > 0)
      offerNegative(br.negatives, b * B + k, c);
  }
  return br;
}

void GraspSearch::offerNegative(std::vector<Negative>& sample, long index, const GraspCandidate& cand) const {
  // The key depends on (seed, index) only: the sample is the same whichever thread or batch
  // order produced the candidates.
  constexpr std::uint64_t kNegativeStream = 0x6e65676174697665ull;  // "negative"
  const std::uint64_t key = deriveSeed(deriveSeed(options_.seed, kNegativeStream), static_cast<std::uint64_t>(index));
  const auto k = static_cast<size_t>(options_.negative_samples);
  auto byKey = [](const Negative& n, std::uint64_t v) { return n.key < v; };
  if (sample.size() >= k && key >= sample.back().key) return;
  const auto at = std::lower_bound(sample.begin(), sample.end(), key, byKey);
  sample.insert(at, Negative{key, index, cand});
  if (sample.size() > k) sample.pop_back();
}

std::vector<GraspSearch::BatchResult> GraspSearch::runRound(long first, long count) {
  std::vector<BatchResult> batches(static_cast<size_t>(count));
  std::vector<char> done(static_cast<size_t>(count), 0);
  std::atomic<long> cursor{0};
  std::atomic<bool> failed{false};
  const std::vector<Eigen::Isometry3d> elites = elites_;
  auto work = [&] {
    StatePair states(*space_);
    for (;;) {
      if (failed.load()) break;
      const long i = cursor.fetch_add(1);
      if (i >= count) break;
      if (options_.time_limit > 0 && elapsed() >= options_.time_limit) break;
      batches[static_cast<size_t>(i)] = runBatch(first + i, elites, states.a, states.b);
      done[static_cast<size_t>(i)] = 1;
    }
  };
  onThreads(options_.threads, failed, work);
  long k = 0;
  while (k < count && done[static_cast<size_t>(k)]) ++k;
  batches.resize(static_cast<size_t>(k));
  return batches;
}

void GraspSearch::merge(std::vector<BatchResult>& batches) {
  const size_t found_before = found_.size();
  for (BatchResult& br : batches) {
    result_.candidates_evaluated += br.evaluated;
    result_.status_counts += br.counts;
    result_.phase_times.sampling_s += br.times.sampling_s;
    result_.phase_times.collision_s += br.times.collision_s;
    result_.phase_times.closing_s += br.times.closing_s;
    result_.phase_times.quality_s += br.times.quality_s;
    for (Negative& n : br.negatives) offerNegative(negatives_, n.index, n.cand);
    for (Found& f : br.fc) {
      if (result_.first_force_closure_s < 0 || f.time_s < result_.first_force_closure_s)
        result_.first_force_closure_s = f.time_s;
      found_.push_back(std::move(f));
    }
  }
  // Ranking of everything found (best first, ties by candidate index: deterministic), kept
  // sorted by merging in each round's new grasps.
  const double sign = lowerIsBetter(options_.evaluator.score_metric) ? -1.0 : 1.0;
  auto better = [this, sign](size_t a, size_t b) {
    const Found& x = found_[a];
    const Found& y = found_[b];
    return x.cand.score != y.cand.score ? sign * x.cand.score > sign * y.cand.score : x.index < y.index;
  };
  const size_t ranked_before = ranked_.size();
  for (size_t i = found_before; i < found_.size(); ++i) ranked_.push_back(i);
  std::sort(ranked_.begin() + static_cast<long>(ranked_before), ranked_.end(), better);
  std::inplace_merge(ranked_.begin(), ranked_.begin() + static_cast<long>(ranked_before), ranked_.end(), better);
}

void GraspSearch::updateElites() {
  elites_.clear();
  for (size_t i : ranked_) {
    if (static_cast<int>(elites_.size()) >= options_.elite_count) break;
    if (farFromAll(elites_, found_[i].cand.X_object_tcp, options_.elite_distance))
      elites_.push_back(found_[i].cand.X_object_tcp);
  }
}

void GraspSearch::search() {
  const double search_start = elapsed();
  bool time_up = false;
  while (next_batch_ < total_batches_ && !time_up) {
    const long first = next_batch_;
    const long count = std::min<long>(options_.round_batches, total_batches_ - first);
    std::vector<BatchResult> batches = runRound(first, count);
    const long completed = static_cast<long>(batches.size());
    merge(batches);
    next_batch_ = first + completed;
    if (completed < count) time_up = true;
    updateElites();
    if (options_.progress) {
      double frac = static_cast<double>(next_batch_) / static_cast<double>(total_batches_);
      if (options_.time_limit > 0) frac = std::max(frac, elapsed() / options_.time_limit);
      options_.progress(std::min(1.0, frac));
    }
  }
  result_.search_time_s = elapsed() - search_start;
  result_.stop_reason = next_batch_ >= total_batches_ ? StopReason::MaxCandidates : StopReason::TimeLimit;
  result_.force_closure_count = static_cast<long>(found_.size());
}

PlanResult GraspSearch::finish() {
  // Best first, distinct, approach pre-grasp -> grasp collision-free.
  StatePair states(*space_);
  ob::State* pre = states.a;
  ob::State* at = states.b;
  const Eigen::Vector3d approach = hand_.config().approach_axis;
  std::vector<Eigen::Isometry3d> chosen;
  long too_close = 0;
  // Ranking by holding under noise takes a longer list by the metric to the robust trials.
  const bool robust_rank = options_.robust_samples > 0 && options_.robust_pool > 0;
  const int pool = robust_rank ? options_.robust_pool * options_.num_grasps : options_.num_grasps;
  for (size_t i : ranked_) {
    Found& f = found_[i];
    if (static_cast<int>(result_.grasps.size()) >= pool) break;
    if (!farFromAll(chosen, f.cand.X_object_tcp, options_.min_pose_distance)) {
      ++too_close;
      continue;
    }
    // Retreat: lift the object off the support plane, else back out along the approach.
    const auto& plane = evaluator_->options().support_plane;
    f.cand.retreat_direction = plane ? plane->normal : Eigen::Vector3d(-(f.cand.X_object_tcp.linear() * approach));
    if (options_.check_approach) {
      const Eigen::Isometry3d X_pre =
          f.cand.X_object_tcp * Eigen::Translation3d(-hand_.config().pregrasp_distance * approach);
      setState(pre, X_pre, f.cand.pregrasp_joints);
      setState(at, f.cand.X_object_tcp, f.cand.pregrasp_joints);
      if (!si_->isValid(pre) || !si_->checkMotion(pre, at)) {
        ++result_.approach_rejected;
        continue;
      }
      if (!retreatIsFree(f.cand)) {
        ++result_.retreat_rejected;
        continue;
      }
    }
    // The search closed proxies of mesh links: close the described meshes again from the same
    // pose; the grasp is what they give (a proxy stops where its mesh may not yet touch).
    if (exact_evaluator_) {
      GraspCandidate exact = exact_evaluator_->evaluate(f.cand.X_object_tcp, true);
      if (!exact.forceClosure()) {
        ++result_.exact_rejected;
        continue;
      }
      exact.retreat_direction = f.cand.retreat_direction;
      f.cand = std::move(exact);
    }
    GraspCandidate g = std::move(f.cand);
    // volume_linf enumerates the Minkowski sum with Qhull: (wrenches per contact + 1)^contacts
    // points. Skipped beyond 3 contacts (seconds per grasp otherwise); a note says so.
    unsigned metrics = options_.output_metrics | quality::kForceClosure | options_.evaluator.score_metric |
                       quality::kGravityResistance;
    const bool skip_linf_volume = g.contacts.size() > 3 && options_.evaluator.score_metric != quality::kVolumeLinf;
    if (skip_linf_volume) metrics &= ~static_cast<unsigned>(quality::kVolumeLinf);
    std::string error;
    if (auto scored = evaluator_->score(g.contacts, metrics, &error)) {
      g.quality = std::move(*scored);
    } else {  // keep the search's metrics, say why the others are missing
      g.quality.notes.push_back("output metrics not computed (the quality module failed: " + error +
                                "); the search's metrics are kept");
    }
    if (!(metrics & quality::kVolumeLinf) && !skip_linf_volume)
      g.quality.notes.push_back("volume_linf not computed by default (Qhull, ~0.1 s per grasp): add it to the output metrics to compute it");
    if (skip_linf_volume && (options_.output_metrics & quality::kVolumeLinf))
      g.quality.notes.push_back("volume_linf skipped by the planner: " + std::to_string(g.contacts.size()) +
                                " contacts (Minkowski enumeration too large)");
    g.score = quality::metricValue(g.quality, options_.evaluator.score_metric);
    if (g.quality.computed & quality::kGravityResistance) {
      g.payload_kg = g.quality.gravity_resistance / kGravity;
      g.gravity_margin = result_.mass > 0 ? g.payload_kg / result_.mass : 0.0;
    }
    chosen.push_back(g.X_object_tcp);
    result_.grasps.push_back(std::move(g));
  }
  const double sign = lowerIsBetter(options_.evaluator.score_metric) ? -1.0 : 1.0;
  if (exact_evaluator_)  // ranked again by the scores on the meshes
    std::stable_sort(result_.grasps.begin(), result_.grasps.end(),
                     [sign](const GraspCandidate& a, const GraspCandidate& b) { return sign * a.score > sign * b.score; });
  if (options_.robust_samples > 0 && !result_.grasps.empty()) {
    const double t_robust = elapsed();
    robustTrials();
    result_.robust_time_s = elapsed() - t_robust;
  }
  if (robust_rank) {  // the most likely to hold under noise first, then the metric
    std::stable_sort(result_.grasps.begin(), result_.grasps.end(), [sign](const GraspCandidate& a, const GraspCandidate& b) {
      const double pa = a.robust ? a.robust->p_gravity_margin : 0.0, pb = b.robust ? b.robust->p_gravity_margin : 0.0;
      return pa != pb ? pa > pb : sign * a.score > sign * b.score;
    });
    if (static_cast<int>(result_.grasps.size()) > options_.num_grasps)
      result_.grasps.resize(static_cast<std::size_t>(options_.num_grasps));
  }
  std::sort(negatives_.begin(), negatives_.end(),
            [](const Negative& a, const Negative& b) { return a.index < b.index; });
  for (Negative& n : negatives_) result_.negatives.push_back(std::move(n.cand));
  if (static_cast<int>(result_.grasps.size()) < options_.num_grasps && !found_.empty())
    result_.notes.push_back(
        std::to_string(result_.grasps.size()) + " of " + std::to_string(options_.num_grasps) +
        " grasps: of " + std::to_string(found_.size()) + " force-closure candidates " +
        std::to_string(too_close) + " were within min_pose_distance (" + roundTrip(options_.min_pose_distance) +
        " m) of a better grasp, " + std::to_string(result_.approach_rejected) + " had a blocked approach, " +
        std::to_string(result_.retreat_rejected) + " a blocked retreat" +
        (exact_evaluator_ ? ", " + std::to_string(result_.exact_rejected) +
                                " were not force closure when closed on the link meshes instead of their proxies"
                          : std::string()));
  // Say when, by the contact model, no output grasp holds the object's weight in every
  // orientation (gravity_margin < 1 for all): ranked first is then only the least weak.
  const GraspCandidate* strongest = nullptr;
  for (const GraspCandidate& g : result_.grasps)
    if ((g.quality.computed & quality::kGravityResistance) && (!strongest || g.gravity_margin > strongest->gravity_margin))
      strongest = &g;
  if (strongest && result_.mass > 0 && strongest->gravity_margin < 1.0) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "no output grasp holds the object's weight in every orientation: the best gravity_margin is %.2f "
                  "(payload %.3g kg, object %.3g kg at grip_force %.3g N per finger); a larger grip_force, "
                  "a lighter object or contacts nearer the centre of mass would raise it",
                  strongest->gravity_margin, strongest->payload_kg, result_.mass, result_.grip_force);
    result_.notes.push_back(text);
  }
  result_.time_s = elapsed();
  return std::move(result_);
}

GraspSearch::Trial GraspSearch::robustTrial(const GraspCandidate& grasp, std::size_t rank, int trial) const {
  const RobustNoise& n = options_.robust_noise;
  Rng rng(deriveSeed(deriveSeed(options_.seed, 0x524F425553540000ull + rank), static_cast<std::uint64_t>(trial)));
  auto gauss3 = [&](double sigma) {
    const double x = rng.gaussian(), y = rng.gaussian(), z = rng.gaussian();
    return Eigen::Vector3d(sigma * x, sigma * y, sigma * z);
  };
  const Eigen::Vector3d t = gauss3(n.translation);
  const Eigen::Vector3d xi = gauss3(n.rotation);
  const double mu = std::max(0.0, hand_.config().mu + n.mu * rng.gaussian());
  const Eigen::Vector3d com = mass_.center_of_mass + gauss3(n.center_of_mass);
  // The object displaced by D (rotation xi about the centre of mass, then t), in its own frame:
  // the hand, placed where the grasp says, sees the object at D, i.e. sits at D^-1 X_object_tcp
  // in the displaced object's frame (the object's BVH stays).
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  const double angle = xi.norm();
  if (angle > 0) D.linear() = Eigen::AngleAxisd(angle, xi / angle).toRotationMatrix();
  D.translation() = mass_.center_of_mass + t - D.linear() * mass_.center_of_mass;
  ScoringOverrides overrides;
  overrides.mu = mu;
  overrides.center_of_mass = com;
  const GraspCandidate c = evaluator_->evaluate(D.inverse() * grasp.X_object_tcp, true, &overrides);
  const quality::Metric metric = options_.evaluator.score_metric;
  Trial r;
  r.force_closure = c.forceClosure();
  r.value = lowerIsBetter(metric) ? quality::kMaxFriction : 0.0;
  if (!r.force_closure) return r;
  r.value = quality::metricValue(c.quality, metric);
  r.holds_gravity = result_.mass > 0 && c.quality.gravity_resistance / kGravity >= result_.mass;
  return r;
}

void GraspSearch::robustTrials() {
  const int N = options_.robust_samples;
  const std::size_t G = result_.grasps.size();
  const long total = static_cast<long>(G) * N;
  std::vector<Trial> trials(static_cast<std::size_t>(total));
  std::atomic<long> cursor{0};
  std::atomic<bool> failed{false};
  onThreads(options_.threads, failed, [&] {
    for (long i; !failed.load() && (i = cursor.fetch_add(1)) < total;)
      trials[static_cast<std::size_t>(i)] = robustTrial(result_.grasps[static_cast<std::size_t>(i / N)],
                                                        static_cast<std::size_t>(i / N), static_cast<int>(i % N));
  });
  const bool lower = lowerIsBetter(options_.evaluator.score_metric);
  for (std::size_t g = 0; g < G; ++g) {
    RobustQuality q;
    q.samples = N;
    q.noise = options_.robust_noise;
    std::vector<double> values;
    for (int k = 0; k < N; ++k) {
      const Trial& t = trials[g * static_cast<std::size_t>(N) + static_cast<std::size_t>(k)];
      q.p_force_closure += t.force_closure;
      q.p_gravity_margin += t.holds_gravity;
      q.mean += t.value;
      values.push_back(lower ? -t.value : t.value);
    }
    q.p_force_closure /= N;
    q.p_gravity_margin /= N;
    q.mean /= N;
    // The 10th percentile of the ranking value (linear interpolation): 90 % of the trials do at
    // least this well (for min_friction, the 90th percentile of the value).
    std::sort(values.begin(), values.end());
    const double pos = 0.1 * (N - 1);
    const std::size_t lo = static_cast<std::size_t>(pos);
    const double frac = pos - static_cast<double>(lo);
    const double p = values[lo] + (lo + 1 < values.size() ? frac * (values[lo + 1] - values[lo]) : 0.0);
    q.p10 = lower ? -p : p;
    result_.grasps[g].robust = q;
  }
}

}  // namespace graspsynth::planner
