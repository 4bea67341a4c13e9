// HDF5 files built in memory (HDF5's core driver) and handed out as one byte image, so that they
// are written with writeFileAtomic like every other output. Used by `dataset merge` and
// `export --format acronym` for ACRONYM's layout. libhdf5 stays inside io/src/hdf5.cpp; a build
// without it (CMake option GRASPSYNTH_HDF5 off) has the same API, whose constructor refuses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace graspsynth::io {

/// Whether this build writes HDF5 (CMake option GRASPSYNTH_HDF5, on when libhdf5 is found).
bool hdf5Supported();

/// One HDF5 file under construction. Paths are absolute or relative to the root ("a/b/c");
/// groups on the way are created. Every call throws std::runtime_error when HDF5 fails (HDF5's
/// own error printing is turned off).
class Hdf5Image {
 public:
  /// An empty file. Throws InputError saying how to enable HDF5 when built without it.
  Hdf5Image();
  ~Hdf5Image();
  Hdf5Image(const Hdf5Image&) = delete;
  Hdf5Image& operator=(const Hdf5Image&) = delete;

  /// A scalar fixed-length string dataset.
  void writeString(const std::string& path, const std::string& value);
  /// A double dataset of shape `dims` (row-major data; {} = a scalar).
  void writeDoubles(const std::string& path, const std::vector<std::size_t>& dims, const std::vector<double>& data);
  void writeScalar(const std::string& path, double value) { writeDoubles(path, {}, {value}); }
  /// An int8 dataset of shape `dims`.
  void writeInt8(const std::string& path, const std::vector<std::size_t>& dims, const std::vector<std::int8_t>& data);
  /// One double dataset of length n per column, `group/NAME` (values NaN where not known).
  void writeColumns(const std::string& group, const std::map<std::string, std::vector<double>>& columns);
  /// A string attribute on the group or dataset at `path` ("/" = the file).
  void writeAttribute(const std::string& path, const std::string& name, const std::string& value);

  /// The file's bytes (flushes first).
  std::string image();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspsynth::io
