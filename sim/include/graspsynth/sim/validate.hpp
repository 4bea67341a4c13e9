// graspsynth validate: each grasp of a grasps file simulated in MuJoCo (2.2.2, Debian's
// libmujoco-dev). The hand's collision geometry is posed at the grasp with its palm fixed, the
// fingers at the grasp's joint values and driven closed by motors whose force at the contacts is
// the hand's grip_force; the object is a free body with the file's object.mass and the mesh's
// inertia at that density. Then gravity from 6 directions (each from the same settled state),
// then a shake (a sinusoidal hand acceleration along x, y and z of the object frame, with gravity
// along the approach). A grasp holds when the object's centre of mass never moves more than
// held_shift from where it settled and it never turns more than held_turn.
//
// MuJoCo collides a mesh geom as its convex hull. The object is therefore split into its
// connected parts (one geom each: exact for the convex parts of a V-HACD collision mesh); a part
// whose volume is less than convex_fraction of its hull's becomes a shell of thin triangle prisms
// (one convex geom per triangle, extruded shell_thickness inward) when it has at most
// max_shell_triangles triangles, else its hull with a warning. Hand mesh links collide as the
// hull of each mesh (a warning names links whose mesh is far from convex).
#pragma once

#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/hand.hpp"

#include <string>
#include <vector>

namespace graspsynth::sim {

/// True when this build has MuJoCo (GRASPSYNTH_WITH_MUJOCO); validate() throws otherwise.
bool available();
/// "MuJoCo 2.2.2" or why not.
std::string engineVersion();

struct ValidateOptions {
  double timestep = 0.001;          ///< s
  double settle_time = 0.3;         ///< s of closing before the tests (no gravity)
  double gravity_time = 0.5;        ///< s per gravity direction
  double shake_time = 1.0;          ///< s per shake axis
  double shake_frequency = 2.0;     ///< Hz
  double shake_amplitude = 0.02;    ///< m (acceleration amplitude (2 pi f)^2 A = 3.2 m/s^2)
  double gravity = 9.81;            ///< m/s^2
  double held_shift = 0.01;         ///< m: the centre of mass stays within this of where it settled
  double held_turn = 0.1745329251994330;  ///< rad (10 degrees)
  double convex_fraction = 0.9;     ///< parts with volume / hull volume below this become shells
  int max_shell_triangles = 4000;
  double shell_thickness = 0.003;   ///< m
  /// m/s: about the fastest a fingertip closes (every moving joint damped by grip_force x
  /// lever^2 / closing_speed; a real gripper's drive closes at 0.02-0.15 m/s). Lightly damped
  /// fingers hit at metres per second: they threw objects or passed through a 1-2 mm blade.
  double closing_speed = 0.05;
  /// m: a contact link's box collides as a grid of boxes at most this large across its two
  /// longer sides (MuJoCo 2.2 gives one contact per geom pair: a single box pad would touch a
  /// face at one point and pivot on it).
  double pad_cell = 0.01;
  bool shake = true;
};

/// Validates options (throws InputError naming the field).
void validate(const ValidateOptions& options);

struct PhaseResult {
  std::string name;        ///< "gravity +x", ..., "shake"
  bool held = false;
  double max_shift = 0.0;  ///< m, of the centre of mass from its settled position
  double max_turn = 0.0;   ///< rad, from the settled orientation
};

struct GraspValidation {
  int rank = 0;
  bool held = false;               ///< every phase held
  bool held_gravity = false;       ///< the 6 gravity phases held
  int gravity_directions_held = 0;
  double max_shift = 0.0, max_turn = 0.0;  ///< over all phases [m, rad]
  double settle_shift = 0.0;       ///< how far closing moved the object [m]
  std::string failed;              ///< first phase that dropped it ("" when held)
  std::vector<PhaseResult> phases;
};

struct ValidationResult {
  std::vector<GraspValidation> grasps;
  int object_geoms = 0;            ///< MuJoCo geoms of the object
  std::string object_collision;    ///< e.g. "17 convex parts" or "1 part as a shell of 1024 prisms"
  std::vector<std::string> warnings;
  double sim_time_s = 0.0, wall_time_s = 0.0;  ///< per run, summed over grasps
};

/// The MJCF text of one grasp (public for tests and for inspection; no MuJoCo needed).
/// `object_mesh` in the object frame (metres), `mass` in kg, `grip_force` in N per finger (each driven finger's motor presses about that).
std::string mjcfModel(const planner::Hand& hand, const geometry::TriangleMesh& object_mesh, double mass,
                      double grip_force, const io::GraspRecord& grasp, const ValidateOptions& options,
                      std::vector<std::string>* warnings = nullptr, std::string* collision = nullptr,
                      int* object_geoms = nullptr);

/// Simulates every grasp of `file` (its object.mass and hand.grip_force are required: InputError
/// naming the field otherwise). Throws std::runtime_error when built without MuJoCo.
ValidationResult validateGrasps(const planner::Hand& hand, const geometry::TriangleMesh& object_mesh,
                                const io::GraspsFile& file, const ValidateOptions& options = {});

}  // namespace graspsynth::sim
