#include "io/hdf5_file.hpp"
#include "io/version.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <fstream>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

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

// What HDF5 recorded of its last failure, as one phrase: the system's message where
// the failure came from the system ("No space left on device", "File too large"),
// otherwise the innermost description. Clears the stack.
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        auto& r = *static_cast<std::string*>(data);
        const std::string desc = e->desc ? e->desc : "";
        const std::string marker = "error message = '";
        const std::size_t at = desc.find(marker);
        if (at != std::string::npos) {
          const std::size_t end = desc.find('\'', at + marker.size());
          r = desc.substr(at + marker.size(), end == std::string::npos ? std::string::npos : end - at - marker.size());
          return 1;  // the system's word is the reason
        }
        if (r.empty()) r = desc;
        return 0;
      },
      &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason;
}

[[noreturn]] void fail(const std::string& what, const std::string& where, const std::string& reason) {
  throw std::runtime_error("HDF5: cannot " + what + " (" + where + ")" + (reason.empty() ? "" : ": " + reason));
}
[[noreturn]] void fail(const std::string& what, const std::string& where) { fail(what, where, hdf5_reason()); }

// The injected failure of fail_write_operation: counts down the checked write operations.
std::int64_t failure_countdown = 0, operations_counted = 0;
bool injected_failure() {
  ++operations_counted;
  return failure_countdown > 0 && --failure_countdown == 0;
}
constexpr const char* injected_reason = "injected failure (fail_write_operation)";

hid_t check(hid_t id, const std::string& what, const std::string& where) {
  if (id < 0) fail(what, where);
  return id;
}

// A write operation's result: a failure (real or injected) throws.
void check_write(herr_t result, const std::string& what, const std::string& where) {
  if (result < 0) fail(what, where);
  if (injected_failure()) fail(what, where, injected_reason);
}

// An object created for writing; an injected failure closes it again (by the
// destructor, while the exception leaves).
Hdf5Object created(hid_t id, herr_t (*close)(hid_t), const std::string& what, const std::string& where) {
  Hdf5Object object(check(id, what, where), close, where);
  if (injected_failure()) fail(what, where, injected_reason);
  return object;
}

// HDF5 prints its own error stack by default; our exceptions say what failed and why.
struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence;

}  // namespace

std::int64_t fail_write_operation(std::int64_t n) {
  failure_countdown = n;
  return std::exchange(operations_counted, 0);
}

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

void Hdf5Object::close() {
  if (id_ < 0 || !close_) return;
  const hid_t id = std::exchange(id_, H5I_INVALID_HID);
  if (close_ == H5Fclose) {
    // Data still in HDF5's caches reach the file here: a full disk shows first in the flush.
    const herr_t flushed = H5Fflush(id, H5F_SCOPE_LOCAL);
    if (flushed < 0 || injected_failure()) {
      const std::string reason = flushed < 0 ? hdf5_reason() : injected_reason;
      close_(id);
      H5Eclear2(H5E_DEFAULT);
      fail("flush file", where_, reason);
    }
  }
  check_write(close_(id), "close", where_);
}

Hdf5Object Hdf5Object::create_group(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  Hdf5Object plist(check(H5Pcreate(H5P_LINK_CREATE), "create property list", w), H5Pclose, w);
  check_write(H5Pset_create_intermediate_group(plist.id(), 1), "set intermediate groups", w);
  return created(H5Gcreate2(id_, name.c_str(), plist.id(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create group", w);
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
  Hdf5Object set =
      created(H5Dcreate2(id_, name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Dclose, "create dataset", w);
  if (!data.empty())
    check_write(H5Dwrite(set.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write dataset", w);
  set.close();
}

template <class T>
std::vector<T> Hdf5Object::read(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  Hdf5Object set(check(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), "open dataset", w), H5Dclose, w);
  Hdf5Object space(check(H5Dget_space(set.id()), "get dataspace", w), H5Sclose, w);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  // A corrupt file may declare extents it does not hold (an unallocated dataset reads as
  // its fill value): its size is checked against what is stored before it is allocated.
  // This layer writes contiguous, uncompressed datasets: every element is stored.
  Hdf5Object type(check(H5Dget_type(set.id()), "get dataset type", w), H5Tclose, w);
  const double declared = static_cast<double>(n) * static_cast<double>(H5Tget_size(type.id()));
  if (n < 0 || (n > 0 && static_cast<double>(H5Dget_storage_size(set.id())) < declared))
    throw std::runtime_error("HDF5: " + w + " declares " + std::to_string(n) + " elements (" +
                             std::to_string(static_cast<long long>(declared)) + " bytes) but stores " +
                             std::to_string(static_cast<long long>(H5Dget_storage_size(set.id()))) + " bytes");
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
  if (H5Tset_size(type.id(), value.size() + 1) < 0 || H5Tset_strpad(type.id(), H5T_STR_NULLTERM) < 0)
    fail("make string type", where);
  return type;
}

// What H5Dread/H5Aread of a fixed-length string gave: up to its first NUL.
std::string trimmed(std::string value) {
  const std::size_t end = value.find('\0');
  if (end != std::string::npos) value.resize(end);
  return value;
}

// One string, of an attribute or a dataset whose type is `type` and dataspace `space`,
// read by `read(memory_type, buffer)`: fixed-length as this layer writes it, or
// variable-length as other writers (h5py) do, its memory given back to HDF5. Anything
// else (a number, an array of strings) is an error naming the object, never a read
// into a buffer of the wrong size.
template <class Read>
std::string read_text(hid_t type, hid_t space, Read read, const std::string& where) {
  if (H5Tget_class(type) != H5T_STRING) throw std::runtime_error("HDF5: " + where + " is not a string");
  if (H5Sget_simple_extent_npoints(space) != 1) throw std::runtime_error("HDF5: " + where + " is not one string");
  if (H5Tis_variable_str(type) > 0) {
    Hdf5Object memory(check(H5Tcopy(H5T_C_S1), "copy string type", where), H5Tclose, where);
    if (H5Tset_size(memory.id(), H5T_VARIABLE) < 0) fail("make string type", where);
    char* text = nullptr;
    if (read(memory.id(), &text) < 0) fail("read string", where);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  std::string value(H5Tget_size(type), '\0');
  if (read(type, value.data()) < 0) fail("read string", where);
  return trimmed(std::move(value));
}
}  // namespace

void Hdf5Object::write_string(const std::string& name, const std::string& value) const {
  const std::string w = where_ + ":" + name;
  const Hdf5Object type = string_type(value, w);
  Hdf5Object space(check(H5Screate(H5S_SCALAR), "create dataspace", w), H5Sclose, w);
  Hdf5Object set = created(H5Dcreate2(id_, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                           H5Dclose, "create dataset", w);
  check_write(H5Dwrite(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str()), "write dataset", w);
  set.close();
}

std::string Hdf5Object::read_string(const std::string& name) const {
  const std::string w = where_ + ":" + name;
  Hdf5Object set(check(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), "open dataset", w), H5Dclose, w);
  Hdf5Object type(check(H5Dget_type(set.id()), "get dataset type", w), H5Tclose, w);
  Hdf5Object space(check(H5Dget_space(set.id()), "get dataspace", w), H5Sclose, w);
  return read_text(
      type.id(), space.id(),
      [&](hid_t memory, void* buffer) { return H5Dread(set.id(), memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer); }, w);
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
  if (H5Aexists(loc, name.c_str()) > 0) check_write(H5Adelete(loc, name.c_str()), "replace attribute", w);
  Hdf5Object space(check(H5Screate(H5S_SCALAR), "create dataspace", w), H5Sclose, w);
  Hdf5Object attr = created(H5Acreate2(loc, name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                            H5Aclose, "create attribute", w);
  check_write(H5Awrite(attr.id(), native_type<T>(), &value), "write attribute", w);
  attr.close();
}

template <class T>
T read_scalar_attribute(hid_t loc, const std::string& name, const std::string& where) {
  const std::string w = where + "@" + name;
  Hdf5Object attr(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute", w), H5Aclose, w);
  Hdf5Object space(check(H5Aget_space(attr.id()), "get attribute dataspace", w), H5Sclose, w);
  // A corrupt file's attribute may be an array: read into one number it would overflow.
  if (H5Sget_simple_extent_npoints(space.id()) != 1) throw std::runtime_error("HDF5: " + w + " is not one number");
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
  if (H5Aexists(id_, name.c_str()) > 0) check_write(H5Adelete(id_, name.c_str()), "replace attribute", w);
  const Hdf5Object type = string_type(value, w);
  Hdf5Object space(check(H5Screate(H5S_SCALAR), "create dataspace", w), H5Sclose, w);
  Hdf5Object attr = created(H5Acreate2(id_, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                            "create attribute", w);
  check_write(H5Awrite(attr.id(), type.id(), value.c_str()), "write attribute", w);
  attr.close();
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
  Hdf5Object space(check(H5Aget_space(attr.id()), "get attribute dataspace", w), H5Sclose, w);
  return read_text(
      type.id(), space.id(), [&](hid_t memory, void* buffer) { return H5Aread(attr.id(), memory, buffer); }, w);
}
bool Hdf5Object::has_attribute(const std::string& name) const { return H5Aexists(id_, name.c_str()) > 0; }

Hdf5Object create_file(const std::filesystem::path& path) {
  // Closing the file fails while objects in it are open (instead of closing it later,
  // when the last one goes, where no error can be seen).
  Hdf5Object access(check(H5Pcreate(H5P_FILE_ACCESS), "create property list", path.string()), H5Pclose, path.string());
  if (H5Pset_fclose_degree(access.id(), H5F_CLOSE_SEMI) < 0) fail("set the close degree", path.string());
  Hdf5Object file = created(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()), H5Fclose,
                            "create file", path.string());
  // Which Gouge wrote it, beside each kind's own format version.
  file.set_attribute("gouge_version", std::string(gouge::version));
  return file;
}

Hdf5Object open_file_read(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no such file: " + path.string());
  return {check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open file (not an HDF5 file?)", path.string()),
          H5Fclose, path.string()};
}

namespace {

[[noreturn]] void fail_system(const std::string& what, const std::filesystem::path& path, int error) {
  throw std::runtime_error("cannot " + what + " " + path.string() + ": " + std::strerror(error));
}

// The temporary file, complete, made `target`: synced, renamed, and the rename synced
// with its folder, so that neither a crash nor a power cut leaves half a file as `target`.
void commit(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail_system("open", temporary, errno);
  const int synced = ::fsync(fd);
  const int sync_error = errno;
  ::close(fd);
  if (synced != 0) fail_system("sync", temporary, sync_error);
  if (injected_failure()) throw std::runtime_error("cannot sync " + temporary.string() + ": " + injected_reason);
  if (injected_failure()) throw std::runtime_error("cannot rename " + temporary.string() + ": " + injected_reason);
  if (::rename(temporary.c_str(), target.c_str()) != 0) fail_system("rename to " + target.string(), temporary, errno);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {  // the rename is done; a folder that cannot be synced loses nothing written
    ::fsync(dir);
    ::close(dir);
  }
}

void remove_quietly(const std::filesystem::path& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

// Free space where `target` goes, against the new file's size: it is written beside
// the old one, so both must fit.
void require_space(const std::filesystem::path& target, std::uintmax_t bytes) {
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  struct statvfs fs {};
  if (::statvfs(folder.c_str(), &fs) != 0) return;  // no estimate; the checked writes still catch a full disk
  const auto free_bytes = static_cast<std::uintmax_t>(fs.f_bavail) * fs.f_frsize;
  if (free_bytes < bytes) {
    const auto kib = [](std::uintmax_t b) { return std::to_string((b + 1023) / 1024) + " KiB"; };
    throw std::runtime_error("not enough free space: the file takes " + kib(bytes) + ", " + kib(free_bytes) +
                             " are free in " + folder.string());
  }
}

// `bytes` as the file `path`, every write, the sync and the close checked.
void write_bytes(const std::filesystem::path& path, const std::vector<char>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_system("create", path, errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    const int error = n < 0 ? errno : ENOSPC;  // a write of 0 bytes: nothing more fits
    if (n <= 0 || injected_failure()) {
      ::close(fd);
      if (n > 0) throw std::runtime_error("cannot write " + path.string() + ": " + injected_reason);
      fail_system("write", path, error);
    }
    done += static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd);
  const int sync_error = errno;
  const int closed = ::close(fd);
  const int close_error = errno;
  if (synced != 0) fail_system("sync", path, sync_error);
  if (closed != 0) fail_system("close", path, close_error);
  if (injected_failure()) throw std::runtime_error("cannot close " + path.string() + ": " + injected_reason);
}

// The file image of an HDF5 file built in memory.
std::vector<char> file_image(Hdf5Object& file) {
  check_write(H5Fflush(file.id(), H5F_SCOPE_LOCAL), "flush file", file.where());
  const ssize_t size = H5Fget_file_image(file.id(), nullptr, 0);
  if (size < 0) fail("get the file image", file.where());
  std::vector<char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file.id(), image.data(), image.size()) != size) fail("get the file image", file.where());
  file.close();
  return image;
}

}  // namespace

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  write_atomically(target, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  });
}

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  std::filesystem::path temporary = target;
  temporary += ".partial";
  try {
    write(temporary);
    commit(temporary, target);
  } catch (...) {
    remove_quietly(temporary);
    throw;
  }
}

namespace {

std::string number_text(double v) { return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"); }

// The first non-finite element of a floating-point dataset or attribute `id` with
// dataspace `space`, read as doubles: its index, or -1.
template <class Read>
std::int64_t first_bad(hid_t space, Read read, double& value) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n <= 0) return -1;
  std::vector<double> data(static_cast<std::size_t>(n));
  if (read(data.data()) < 0) return -1;
  for (std::size_t i = 0; i < data.size(); ++i)
    if (!std::isfinite(data[i])) {
      value = data[i];
      return static_cast<std::int64_t>(i);
    }
  return -1;
}

struct NonFiniteWalk {
  std::string found;
};

std::string attribute_non_finite(hid_t object, const std::string& path) {
  struct Walk {
    std::string path, found;
  } walk{path, {}};
  hsize_t index = 0;
  H5Aiterate2(
      object, H5_INDEX_NAME, H5_ITER_INC, &index,
      [](hid_t location, const char* name, const H5A_info_t*, void* data) -> herr_t {
        auto& w = *static_cast<Walk*>(data);
        const hid_t attr = H5Aopen(location, name, H5P_DEFAULT);
        if (attr < 0) return 0;
        const hid_t type = H5Aget_type(attr);
        if (type >= 0 && H5Tget_class(type) == H5T_FLOAT) {
          const hid_t space = H5Aget_space(attr);
          double value = 0;
          const std::int64_t at = first_bad(
              space, [&](double* d) { return H5Aread(attr, H5T_NATIVE_DOUBLE, d); }, value);
          if (at >= 0)
            w.found = "attribute " + w.path + "@" + name +
                      (H5Sget_simple_extent_npoints(space) > 1 ? "[" + std::to_string(at) + "]" : std::string()) +
                      " = " + number_text(value);
          H5Sclose(space);
        }
        if (type >= 0) H5Tclose(type);
        H5Aclose(attr);
        return w.found.empty() ? 0 : 1;
      },
      &walk);
  return walk.found;
}

}  // namespace

std::string message_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

std::string extents_text(const std::vector<std::size_t>& extents) {
  if (extents.empty()) return "of a scalar";
  std::string t;
  for (std::size_t k = 0; k < extents.size(); ++k) t += (k > 0 ? " x " : "") + std::to_string(extents[k]);
  return t;
}

std::string first_non_finite(const Hdf5Object& file) {
  NonFiniteWalk walk;
  walk.found = attribute_non_finite(file.id(), "/");
  if (!walk.found.empty()) return walk.found;
  H5Ovisit(
      file.id(), H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        auto& w = *static_cast<NonFiniteWalk*>(data);
        if (std::strcmp(name, ".") == 0) return 0;
        const std::string path = std::string("/") + name;
        const hid_t object = H5Oopen(root, name, H5P_DEFAULT);
        if (object < 0) return 0;
        w.found = attribute_non_finite(object, path);
        if (w.found.empty() && info->type == H5O_TYPE_DATASET) {
          const hid_t type = H5Dget_type(object);
          if (type >= 0 && H5Tget_class(type) == H5T_FLOAT) {
            const hid_t space = H5Dget_space(object);
            double value = 0;
            const std::int64_t at = first_bad(
                space, [&](double* d) { return H5Dread(object, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d); },
                value);
            if (at >= 0) w.found = "dataset " + path + "[" + std::to_string(at) + "] = " + number_text(value);
            H5Sclose(space);
          }
          if (type >= 0) H5Tclose(type);
        }
        H5Oclose(object);
        return w.found.empty() ? 0 : 1;
      },
      &walk);
  return walk.found;
}

void write_hdf5_atomically(const std::filesystem::path& target, const std::string& format,
                           const std::function<void(const Hdf5Object& file)>& fill, Finite finite) {
  std::filesystem::path temporary = target;
  temporary += ".partial";
  try {
    // Built in memory (the core driver without a backing file), so that HDF5 itself never
    // meets an I/O error: a failed write inside HDF5 leaves a file it cannot close, which
    // it tries again at exit and crashes on (SIGSEGV in H5F__close_cb, HDF5 1.10). The
    // file reaches the disk below, through checked system calls.
    std::vector<char> image;
    {
      Hdf5Object access(check(H5Pcreate(H5P_FILE_ACCESS), "create property list", temporary.string()), H5Pclose,
                        temporary.string());
      if (H5Pset_fapl_core(access.id(), 1 << 20, 0) < 0 || H5Pset_fclose_degree(access.id(), H5F_CLOSE_SEMI) < 0)
        fail("set up the file in memory", temporary.string());
      Hdf5Object file = created(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()), H5Fclose,
                                "create file", temporary.string());
      file.set_attribute("format", format);
      file.set_attribute("gouge_version", std::string(gouge::version));
      fill(file);
      if (finite == Finite::required) {
        const std::string bad = first_non_finite(file);
        if (!bad.empty())
          throw NonFiniteOutputError(target.string() + " was not written (the previous file is kept): its " + bad +
                                     " is not finite");
      }
      image = file_image(file);
    }
    require_space(target, image.size());
    write_bytes(temporary, image);
    // What was written reads back: the file opens and its format is the one written.
    std::string reason;
    try {
      if (open_file_read(temporary).attribute_string("format") != format) reason = "its format is not '" + format + "'";
    } catch (const std::exception& e) {
      reason = e.what();
    }
    if (injected_failure()) reason = injected_reason;
    if (!reason.empty())
      throw std::runtime_error("HDF5: " + temporary.string() + " does not read back after writing: " + reason);
    commit(temporary, target);
  } catch (const NonFiniteOutputError&) {
    remove_quietly(temporary);
    throw;
  } catch (const std::exception& e) {
    remove_quietly(temporary);
    throw std::runtime_error("cannot write " + target.string() + " (the previous file is kept): " + e.what());
  } catch (...) {
    remove_quietly(temporary);
    throw;
  }
}

}  // namespace gouge::io
