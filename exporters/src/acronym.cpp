// ACRONYM's HDF5 layout (NVlabs/acronym, acronym_tools/acronym.py): object/file, object/scale,
// object/mass, grasps/transforms N x 4 x 4 in its gripper convention, qualities per grasp.
#include "acronym.hpp"

#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/io/hdf5.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace graspsynth::exporters {
namespace {

std::vector<double> rowMajor(const Eigen::Matrix4d& m) {
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(m(r, c));
  return v;
}

}  // namespace

Eigen::Isometry3d acronymGripperInTcp(const io::HandInfo& hand) {
  const Eigen::Vector3d z = hand.approach_axis_tcp.normalized();
  const Eigen::Vector3d x = (hand.closing_axis_tcp - hand.closing_axis_tcp.dot(z) * z).normalized();
  Eigen::Isometry3d X_tcp_gripper = Eigen::Isometry3d::Identity();
  X_tcp_gripper.linear().col(0) = x;
  X_tcp_gripper.linear().col(1) = z.cross(x);
  X_tcp_gripper.linear().col(2) = z;
  X_tcp_gripper.translation() = hand.X_tcp_root->translation();
  return X_tcp_gripper;
}

std::string acronym(const io::GraspsFile& file) {
  io::Hdf5Image h5;
  const double scale = geometry::metresPerUnit(geometry::unitsFromString(file.object.units)) * file.object.scale;
  h5.writeString("object/file", file.object.file);
  h5.writeScalar("object/scale", scale);
  if (file.object.mass) h5.writeScalar("object/mass", *file.object.mass);

  const std::size_t n = file.grasps.size();
  const Eigen::Isometry3d X_tcp_gripper = acronymGripperInTcp(file.hand);
  std::vector<double> transforms;
  std::vector<std::int8_t> force_closure;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, std::vector<double>> columns;
  auto column = [&](const std::string& name) -> std::vector<double>& {
    auto& c = columns[name];
    c.resize(n, nan);
    return c;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const io::GraspRecord& g = file.grasps[i];
    const std::vector<double> m = rowMajor((g.X_object_tcp * X_tcp_gripper).matrix());
    transforms.insert(transforms.end(), m.begin(), m.end());
    force_closure.push_back(g.quality.force_closure ? 1 : 0);
    column("score")[i] = g.score;
    for (const quality::MetricInfo& info : quality::metricTable())
      if (!info.boolean && (g.quality.computed & info.metric)) column(info.name)[i] = g.quality.*info.value;
    if (g.payload_kg) column("payload_kg")[i] = *g.payload_kg;
    if (g.gravity_margin) column("gravity_margin")[i] = *g.gravity_margin;
  }
  h5.writeDoubles("grasps/transforms", {n, 4, 4}, transforms);
  h5.writeInt8("grasps/qualities/graspsynth/force_closure", {n}, force_closure);
  h5.writeColumns("grasps/qualities/graspsynth", columns);
  // What the convention needs to get back to the file: X_object_tcp = transforms[i] * X_gripper_tcp.
  h5.writeDoubles("graspsynth/X_gripper_tcp", {4, 4}, rowMajor(X_tcp_gripper.inverse().matrix()));
  h5.writeString("graspsynth/schema", file.schema);
  h5.writeString("graspsynth/hand", file.hand.name);
  h5.writeString("graspsynth/root_link", file.hand.root_link);
  h5.writeString("graspsynth/metric", file.run.metric);
  h5.writeAttribute("grasps/transforms", "convention",
                    "ACRONYM gripper frame in the object frame: origin at the hand's root link, z = approach "
                    "axis, x = closing axis, y = z cross x; X_object_tcp = transform * graspsynth/X_gripper_tcp");
  return h5.image();
}

}  // namespace graspsynth::exporters
