// The MuJoCo side of graspsynth validate (see validate.hpp): load each grasp's MJCF from a
// virtual file, settle, then the gravity and shake phases in simulated time.
#include "graspsynth/sim/validate.hpp"

#include "graspsynth/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#ifdef GRASPSYNTH_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace graspsynth::sim {

bool available() {
#ifdef GRASPSYNTH_HAVE_MUJOCO
  return true;
#else
  return false;
#endif
}

std::string engineVersion() {
#ifdef GRASPSYNTH_HAVE_MUJOCO
  return std::string("MuJoCo ") + mj_versionString();
#else
  return "built without MuJoCo";
#endif
}

void validate(const ValidateOptions& o) {
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0)) throw InputError(field, roundTrip(v) + " is invalid, expected a finite value > 0");
  };
  positive(o.timestep, "timestep");
  if (o.timestep > 0.01) throw InputError("timestep", roundTrip(o.timestep) + " s is too large, expected <= 0.01");
  positive(o.settle_time, "settle_time");
  positive(o.gravity_time, "gravity_time");
  positive(o.shake_time, "shake_time");
  positive(o.shake_frequency, "shake_frequency");
  positive(o.gravity, "gravity");
  positive(o.held_shift, "held_shift");
  positive(o.held_turn, "held_turn");
  positive(o.shell_thickness, "shell_thickness");
  positive(o.closing_speed, "closing_speed");
  positive(o.pad_cell, "pad_cell");
  if (!(o.shake_amplitude >= 0 && std::isfinite(o.shake_amplitude)))
    throw InputError("shake_amplitude", roundTrip(o.shake_amplitude) + " is invalid, expected a finite value >= 0");
  if (!(o.convex_fraction >= 0 && o.convex_fraction <= 1))
    throw InputError("convex_fraction", roundTrip(o.convex_fraction) + " is invalid, expected a value in [0, 1]");
}

#ifdef GRASPSYNTH_HAVE_MUJOCO
namespace {

// MuJoCo's default error handler exits the process: turn errors into exceptions, keep warnings.
thread_local std::string* g_warnings = nullptr;
void onError(const char* msg) { throw std::runtime_error(std::string("MuJoCo: ") + msg); }
void onWarning(const char* msg) {
  if (g_warnings) *g_warnings += std::string(msg) + "; ";
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> loadFromString(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "graspsynth.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the virtual model file");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo cannot load the grasp model: ") + error);
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

struct State {
  std::vector<mjtNum> qpos, qvel, act, warm;
  mjtNum time = 0;
};
State save(const mjModel* m, const mjData* d) {
  State s;
  s.qpos.assign(d->qpos, d->qpos + m->nq);
  s.qvel.assign(d->qvel, d->qvel + m->nv);
  s.act.assign(d->act, d->act + m->na);
  s.warm.assign(d->qacc_warmstart, d->qacc_warmstart + m->nv);
  s.time = d->time;
  return s;
}
void restore(const mjModel* m, mjData* d, const State& s) {
  std::copy(s.qpos.begin(), s.qpos.end(), d->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), d->qvel);
  std::copy(s.act.begin(), s.act.end(), d->act);
  std::copy(s.warm.begin(), s.warm.end(), d->qacc_warmstart);
  d->time = s.time;
  mj_forward(m, d);
}

int badWarnings(const mjData* d) {
  return d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQVEL].number + d->warning[mjWARN_BADQPOS].number;
}

}  // namespace
#endif

ValidationResult validateGrasps(const planner::Hand& hand, const geometry::TriangleMesh& mesh,
                                const io::GraspsFile& file, const ValidateOptions& o) {
  validate(o);
  if (!file.object.mass) throw InputError("object.mass", "missing: the grasps file predates grasp strength; re-run plan");
  if (!file.hand.grip_force) throw InputError("hand.grip_force", "missing: the grasps file predates grasp strength; re-run plan");
#ifndef GRASPSYNTH_HAVE_MUJOCO
  (void)hand;
  (void)mesh;
  throw std::runtime_error("this graspsynth was built without MuJoCo: install libmujoco-dev and rebuild");
#else
  mju_user_error = onError;
  mju_user_warning = onWarning;
  ValidationResult result;
  const auto wall0 = std::chrono::steady_clock::now();
  for (const io::GraspRecord& g : file.grasps) {
    std::vector<std::string> warnings;
    std::string collision;
    int geoms = 0;
    const std::string xml = mjcfModel(hand, mesh, *file.object.mass, *file.hand.grip_force, g, o, &warnings, &collision, &geoms);
    for (const std::string& w : warnings)
      if (std::find(result.warnings.begin(), result.warnings.end(), w) == result.warnings.end()) result.warnings.push_back(w);
    result.object_geoms = geoms;
    result.object_collision = collision;
    std::string mj_warnings;
    g_warnings = &mj_warnings;
    auto model = loadFromString(xml);
    mjModel* m = model.get();
    std::unique_ptr<mjData, DataDeleter> data(mj_makeData(m));
    mjData* d = data.get();
    // Finger joints at the grasp's values (mimic joints through the hand model), object at rest.
    Eigen::VectorXd q(hand.dof());
    for (int i = 0; i < hand.dof(); ++i)
      for (const auto& [n, v] : g.grasp_joints)
        if (n == hand.actuated()[static_cast<std::size_t>(i)].name) q[i] = v;
    const Eigen::VectorXd values = hand.jointValues(q);
    for (std::size_t j = 0; j < hand.joints().size(); ++j) {
      const int id = mj_name2id(m, mjOBJ_JOINT, ("j_" + hand.joints()[j].name).c_str());
      if (id >= 0) d->qpos[m->jnt_qposadr[id]] = values[static_cast<Eigen::Index>(j)];
    }
    for (int i = 0; i < hand.dof(); ++i) {
      const planner::ActuatedJoint& a = hand.actuated()[static_cast<std::size_t>(i)];
      const int id = mj_name2id(m, mjOBJ_ACTUATOR, ("m_" + a.name).c_str());
      d->ctrl[id] = (a.closed >= a.open ? 1.0 : -1.0) * m->actuator_ctrlrange[2 * id + 1];
    }
    mj_forward(m, d);
    const int body = mj_name2id(m, mjOBJ_BODY, "object");
    auto com = [&] { return Eigen::Vector3d(d->xipos[3 * body], d->xipos[3 * body + 1], d->xipos[3 * body + 2]); };
    auto orientation = [&] {
      return Eigen::Quaterniond(d->xquat[4 * body], d->xquat[4 * body + 1], d->xquat[4 * body + 2], d->xquat[4 * body + 3]);
    };
    const Eigen::Vector3d com0 = com();
    auto steps = [&](double seconds) { return static_cast<long>(std::ceil(seconds / o.timestep - 1e-9)); };
    long simulated = 0;
    for (long k = 0; k < steps(o.settle_time); ++k, ++simulated) mj_step(m, d);
    GraspValidation v;
    v.rank = g.rank;
    v.settle_shift = (com() - com0).norm();
    const State settled = save(m, d);
    const Eigen::Vector3d p0 = com();
    const Eigen::Quaterniond r0 = orientation();
    // Runs a phase with gravity(t) (object frame = world), tracking shift and turn.
    auto phase = [&](const std::string& name, double seconds, const std::function<Eigen::Vector3d(double)>& gravity) {
      PhaseResult p;
      p.name = name;
      const int bad0 = badWarnings(d);
      const double t0 = d->time;
      for (long k = 0; k < steps(seconds); ++k) {
        const Eigen::Vector3d gv = gravity(d->time - t0);
        for (int a = 0; a < 3; ++a) m->opt.gravity[a] = gv[a];
        mj_step(m, d);
        ++simulated;
        const Eigen::Vector3d c = com();
        if (!c.allFinite()) {
          p.max_shift = 1e9;
          break;
        }
        p.max_shift = std::max(p.max_shift, (c - p0).norm());
        p.max_turn = std::max(p.max_turn, r0.angularDistance(orientation()));
        if (p.max_shift > 10 * o.held_shift + 0.05) break;  // dropped: no need to watch it fall
      }
      p.held = p.max_shift <= o.held_shift && p.max_turn <= o.held_turn && badWarnings(d) == bad0;
      if (badWarnings(d) != bad0) p.name += " (simulation unstable)";
      return p;
    };
    const char* axes[] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis)
      for (const double sign : {1.0, -1.0}) {
        restore(m, d, settled);
        Eigen::Vector3d dir = Eigen::Vector3d::Zero();
        dir[axis] = sign;
        const PhaseResult p = phase(std::string("gravity ") + (sign > 0 ? "+" : "-") + axes[axis], o.gravity_time,
                                    [&](double) { return Eigen::Vector3d(o.gravity * dir); });
        v.gravity_directions_held += p.held;
        v.phases.push_back(p);
      }
    v.held_gravity = v.gravity_directions_held == 6;
    bool held = v.held_gravity;
    if (o.shake) {
      // A hand shaken along x, y, z in turn (x(t) = A sin(w t)) with gravity along the approach
      // (a grasp from above): in the hand's frame the object feels g - x''(t).
      restore(m, d, settled);
      const Eigen::Vector3d down = (g.approach_direction.normalized()) * o.gravity;
      const double w = 2 * M_PI * o.shake_frequency;
      PhaseResult shake;
      shake.name = "shake";
      shake.held = true;
      for (int axis = 0; axis < 3; ++axis) {
        const PhaseResult p = phase(std::string("shake ") + axes[axis], o.shake_time, [&](double t) {
          Eigen::Vector3d gv = down;
          gv[axis] += o.shake_amplitude * w * w * std::sin(w * t);
          return gv;
        });
        shake.held = shake.held && p.held;
        shake.max_shift = std::max(shake.max_shift, p.max_shift);
        shake.max_turn = std::max(shake.max_turn, p.max_turn);
        if (!p.held) break;
      }
      v.phases.push_back(shake);
      held = held && shake.held;
    }
    for (const PhaseResult& p : v.phases) {
      if (!p.held && v.failed.empty()) v.failed = p.name;
      v.max_shift = std::max(v.max_shift, std::min(p.max_shift, 1e3));
      v.max_turn = std::max(v.max_turn, p.max_turn);
    }
    v.held = held;
    result.sim_time_s += static_cast<double>(simulated) * o.timestep;
    g_warnings = nullptr;
    if (!mj_warnings.empty()) result.warnings.push_back("grasp " + std::to_string(g.rank) + ": " + mj_warnings);
    result.grasps.push_back(v);
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
#endif
}

}  // namespace graspsynth::sim
