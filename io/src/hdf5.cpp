// Hdf5Image with libhdf5 (see hdf5.hpp): a core-driver file without a backing store.
#include "graspsynth/io/hdf5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>

namespace graspsynth::io {
namespace {

// Throws on a negative HDF5 status or id.
hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}

// Closes an HDF5 handle on scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(check(i, what)), close(c) {}
  ~Handle() { close(id); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

}  // namespace

struct Hdf5Image::Impl {
  hid_t file = -1;
  hid_t lcpl = -1;  // link creation: intermediate groups on

  void dataset(const std::string& path, hid_t type, hid_t space, const void* data) {
    const Handle set(H5Dcreate2(file, path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, path);
    if (data) check(H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path);
  }
  void array(const std::string& path, hid_t type, const std::vector<std::size_t>& dims, const void* data, std::size_t n) {
    const std::vector<hsize_t> d(dims.begin(), dims.end());
    const Handle space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr),
                       H5Sclose, "space of " + path);
    dataset(path, type, space.id, n > 0 ? data : nullptr);
  }
};

bool hdf5Supported() { return true; }

Hdf5Image::Hdf5Image() : impl_(std::make_unique<Impl>()) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr dumps
  const Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
  check(H5Pset_fapl_core(fapl.id, 1 << 20, 0), "core driver");  // in memory, no backing file
  impl_->file = check(H5Fcreate("graspsynth.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id), "create");
  impl_->lcpl = check(H5Pcreate(H5P_LINK_CREATE), "link property list");
  H5Pset_create_intermediate_group(impl_->lcpl, 1);
}

Hdf5Image::~Hdf5Image() {
  if (impl_->lcpl >= 0) H5Pclose(impl_->lcpl);
  if (impl_->file >= 0) H5Fclose(impl_->file);
}

void Hdf5Image::writeString(const std::string& path, const std::string& value) {
  const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(type.id, std::max<size_t>(1, value.size()));
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  impl_->dataset(path, type.id, space.id, value.c_str());
}

void Hdf5Image::writeDoubles(const std::string& path, const std::vector<std::size_t>& dims, const std::vector<double>& data) {
  impl_->array(path, H5T_NATIVE_DOUBLE, dims, data.data(), data.size());
}

void Hdf5Image::writeInt8(const std::string& path, const std::vector<std::size_t>& dims, const std::vector<std::int8_t>& data) {
  impl_->array(path, H5T_NATIVE_INT8, dims, data.data(), data.size());
}

void Hdf5Image::writeColumns(const std::string& group, const std::map<std::string, std::vector<double>>& columns) {
  for (const auto& [name, values] : columns) writeDoubles(group + "/" + name, {values.size()}, values);
}

void Hdf5Image::writeAttribute(const std::string& path, const std::string& name, const std::string& value) {
  const Handle object(H5Oopen(impl_->file, path.c_str(), H5P_DEFAULT), H5Oclose, path);
  const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(type.id, std::max<size_t>(1, value.size()));
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  const Handle attr(H5Acreate2(object.id, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, name);
  check(H5Awrite(attr.id, type.id, value.c_str()), name);
}

std::string Hdf5Image::image() {
  check(H5Fflush(impl_->file, H5F_SCOPE_GLOBAL), "flush");
  const ssize_t size = H5Fget_file_image(impl_->file, nullptr, 0);
  check(size, "file image size");
  std::string bytes(static_cast<size_t>(size), '\0');
  check(H5Fget_file_image(impl_->file, bytes.data(), bytes.size()), "file image");
  return bytes;
}

}  // namespace graspsynth::io
