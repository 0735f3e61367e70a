#include "io/hdf5_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>
#include <system_error>

namespace gouge::io {
namespace {

template <class T>
hid_t native_type();
template <>
hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t native_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
hid_t native_type<std::uint32_t>() {
  return H5T_NATIVE_UINT32;
}
template <>
hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
hid_t native_type<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}

[[noreturn]] void fail(const std::string& what, const std::string& where) {
  throw std::runtime_error("HDF5: cannot " + what + " (" + where + ")");
}

hid_t check(hid_t id, const std::string& what, const std::string& where) {
  if (id < 0) fail(what, where);
  return id;
}

// HDF5 prints its own error stack by default; our exceptions say what failed.
struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence;

}  // namespace

Hdf5Object::Hdf5Object(hid_t id, herr_t (*close)(hid_t), std::string where)
    : id_(id), close_(close), where_(std::move(where)) {}

Hdf5Object::Hdf5Object(Hdf5Object&& o) noexcept : id_(o.id_), close_(o.close_), where_(std::move(o.where_)) {
  o.id_ = H5I_INVALID_HID;
}

Hdf5Object& Hdf5Object::operator=(Hdf5Object&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && close_) close_(id_);
    id_ = o.id_;
    close_ = o.close_;
    where_ = std::move(o.where_);
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

Hdf5Object::~Hdf5Object() {
  if (id_ >= 0 && close_) close_(id_);
}

Hdf5Object Hdf5Object::create_group(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  Hdf5Object plist(H5Pcreate(H5P_LINK_CREATE), H5Pclose, w);
  H5Pset_create_intermediate_group(plist.id(), 1);
  return {check(H5Gcreate2(id_, name.c_str(), plist.id(), H5P_DEFAULT, H5P_DEFAULT), "create group", w), H5Gclose, w};
}

Hdf5Object Hdf5Object::open_group(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  return {check(H5Gopen2(id_, name.c_str(), H5P_DEFAULT), "open group", w), H5Gclose, w};
}

bool Hdf5Object::exists(const std::string& path) const {
  // Check each component: H5Lexists fails on a missing intermediate group.
  std::string prefix;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::string part = path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (!part.empty()) {
      prefix += (prefix.empty() ? "" : "/") + part;
      if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

std::vector<std::string> Hdf5Object::children() const {
  std::vector<std::string> names;
  H5Literate(
      id_, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

template <class T>
void Hdf5Object::write(const std::string& name, const std::vector<T>& data, std::size_t columns) const {
  const std::string w = where_ + ":" + name;
  const hsize_t dims[2] = {static_cast<hsize_t>(columns > 0 ? data.size() / columns : 0),
                           static_cast<hsize_t>(columns)};
  Hdf5Object space(check(H5Screate_simple(columns > 1 ? 2 : 1, dims, nullptr), "create dataspace", w), H5Sclose, w);
  Hdf5Object set(
      check(H5Dcreate2(id_, name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
            "create dataset", w),
      H5Dclose, w);
  if (!data.empty() && H5Dwrite(set.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail("write dataset", w);
}

template <class T>
std::vector<T> Hdf5Object::read(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  Hdf5Object set(check(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), "open dataset", w), H5Dclose, w);
  Hdf5Object space(check(H5Dget_space(set.id()), "get dataspace", w), H5Sclose, w);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  std::vector<T> data(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(set.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail("read dataset", w);
  return data;
}

std::vector<std::size_t> Hdf5Object::extents(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  Hdf5Object set(check(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), "open dataset", w), H5Dclose, w);
  Hdf5Object space(check(H5Dget_space(set.id()), "get dataspace", w), H5Sclose, w);
  hsize_t dims[H5S_MAX_RANK];
  const int rank = H5Sget_simple_extent_dims(space.id(), dims, nullptr);
  if (rank < 0) fail("get extents", w);
  return {dims, dims + rank};
}

namespace {
// A fixed-length, NUL-terminated string type for `value`.
Hdf5Object string_type(const std::string& value, const std::string& where) {
  Hdf5Object type(check(H5Tcopy(H5T_C_S1), "copy string type", where), H5Tclose, where);
  H5Tset_size(type.id(), value.size() + 1);
  H5Tset_strpad(type.id(), H5T_STR_NULLTERM);
  return type;
}

// What H5Dread/H5Aread of a fixed-length string gave: up to its first NUL.
std::string trimmed(std::string value) {
  const std::size_t end = value.find('\0');
  if (end != std::string::npos) value.resize(end);
  return value;
}
}  // namespace

void Hdf5Object::write_string(const std::string& name, const std::string& value) const {
  const std::string w = where_ + ":" + name;
  const Hdf5Object type = string_type(value, w);
  Hdf5Object space(check(H5Screate(H5S_SCALAR), "create dataspace", w), H5Sclose, w);
  Hdf5Object set(check(H5Dcreate2(id_, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       "create dataset", w),
                 H5Dclose, w);
  if (H5Dwrite(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str()) < 0) fail("write dataset", w);
}

std::string Hdf5Object::read_string(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  Hdf5Object set(check(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), "open dataset", w), H5Dclose, w);
  Hdf5Object type(check(H5Dget_type(set.id()), "get dataset type", w), H5Tclose, w);
  std::string value(H5Tget_size(type.id()), '\0');
  if (H5Dread(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data()) < 0) fail("read dataset", w);
  return trimmed(std::move(value));
}

#define GOUGE_HDF5_INSTANTIATE(T)                                                                   \
  template void Hdf5Object::write<T>(const std::string&, const std::vector<T>&, std::size_t) const; \
  template std::vector<T> Hdf5Object::read<T>(const std::string&) const;
GOUGE_HDF5_INSTANTIATE(double)
GOUGE_HDF5_INSTANTIATE(std::int32_t)
GOUGE_HDF5_INSTANTIATE(std::uint32_t)
GOUGE_HDF5_INSTANTIATE(std::int64_t)
GOUGE_HDF5_INSTANTIATE(std::uint8_t)
#undef GOUGE_HDF5_INSTANTIATE

namespace {
template <class T>
void scalar_attribute(hid_t loc, const std::string& name, const T& value, const std::string& where) {
  const std::string w = where + "@" + name;
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  Hdf5Object space(check(H5Screate(H5S_SCALAR), "create dataspace", w), H5Sclose, w);
  Hdf5Object attr(check(H5Acreate2(loc, name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                        "create attribute", w),
                  H5Aclose, w);
  if (H5Awrite(attr.id(), native_type<T>(), &value) < 0) fail("write attribute", w);
}

template <class T>
T read_scalar_attribute(hid_t loc, const std::string& name, const std::string& where) {
  const std::string w = where + "@" + name;
  Hdf5Object attr(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute", w), H5Aclose, w);
  T value{};
  if (H5Aread(attr.id(), native_type<T>(), &value) < 0) fail("read attribute", w);
  return value;
}
}  // namespace

void Hdf5Object::set_attribute(const std::string& name, double value) const {
  scalar_attribute(id_, name, value, where_);
}
void Hdf5Object::set_attribute(const std::string& name, std::int64_t value) const {
  scalar_attribute(id_, name, value, where_);
}
void Hdf5Object::set_attribute(const std::string& name, const std::string& value) const {
  const std::string w = where_ + "@" + name;
  if (H5Aexists(id_, name.c_str()) > 0) H5Adelete(id_, name.c_str());
  const Hdf5Object type = string_type(value, w);
  Hdf5Object space(check(H5Screate(H5S_SCALAR), "create dataspace", w), H5Sclose, w);
  Hdf5Object attr(
      check(H5Acreate2(id_, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), "create attribute", w),
      H5Aclose, w);
  if (H5Awrite(attr.id(), type.id(), value.c_str()) < 0) fail("write attribute", w);
}

double Hdf5Object::attribute_double(const std::string& name) const {
  return read_scalar_attribute<double>(id_, name, where_);
}
std::int64_t Hdf5Object::attribute_int(const std::string& name) const {
  return read_scalar_attribute<std::int64_t>(id_, name, where_);
}
std::string Hdf5Object::attribute_string(const std::string& name) const {
  const std::string w = where_ + "@" + name;
  Hdf5Object attr(check(H5Aopen(id_, name.c_str(), H5P_DEFAULT), "open attribute", w), H5Aclose, w);
  Hdf5Object type(check(H5Aget_type(attr.id()), "get attribute type", w), H5Tclose, w);
  std::string value(H5Tget_size(type.id()), '\0');
  if (H5Aread(attr.id(), type.id(), value.data()) < 0) fail("read attribute", w);
  return trimmed(std::move(value));
}
bool Hdf5Object::has_attribute(const std::string& name) const { return H5Aexists(id_, name.c_str()) > 0; }

Hdf5Object create_file(const std::filesystem::path& path) {
  return {check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create file", path.string()),
          H5Fclose, path.string()};
}

Hdf5Object open_file_read(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no such file: " + path.string());
  return {check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open file (not an HDF5 file?)", path.string()),
          H5Fclose, path.string()};
}

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  std::filesystem::path temporary = target;
  temporary += ".partial";
  try {
    write(temporary);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  // The data must be on disk before the rename makes it the target.
  const int fd = ::open(temporary.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  std::filesystem::rename(temporary, target);
}

}  // namespace gouge::io
