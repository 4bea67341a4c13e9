// Hdf5Image in a build without HDF5 (GRASPSYNTH_HDF5 off): refused, saying how to enable it.
#include "graspsynth/io/hdf5.hpp"

#include "graspsynth/core/error.hpp"

namespace graspsynth::io {

struct Hdf5Image::Impl {};

bool hdf5Supported() { return false; }

Hdf5Image::Hdf5Image() {
  throw InputError("", "this graspsynth was built without HDF5: install libhdf5-dev (apt-get install libhdf5-dev) "
                       "and reconfigure with the CMake option GRASPSYNTH_HDF5=ON (bash scripts/setup.sh does both)");
}
Hdf5Image::~Hdf5Image() = default;
void Hdf5Image::writeString(const std::string&, const std::string&) {}
void Hdf5Image::writeDoubles(const std::string&, const std::vector<std::size_t>&, const std::vector<double>&) {}
void Hdf5Image::writeInt8(const std::string&, const std::vector<std::size_t>&, const std::vector<std::int8_t>&) {}
void Hdf5Image::writeColumns(const std::string&, const std::map<std::string, std::vector<double>>&) {}
void Hdf5Image::writeAttribute(const std::string&, const std::string&, const std::string&) {}
std::string Hdf5Image::image() { return ""; }

}  // namespace graspsynth::io
