#pragma once
// A thin RAII layer over the HDF5 C API (the OpenMPI flavour that deal.II links has
// no C++ API): files, groups, one-dimensional or N×k datasets of plain numbers, scalar
// string datasets, and scalar/string attributes. Errors throw std::runtime_error naming
// the file and object and, where HDF5 or the system gave one, the reason ("No space left
// on device"); HDF5's own printing of its error stack is off. The one HDF5 layer of the
// project: the DEM, the coarse-graining and the FE model all write and read through it.
// Every write, flush and close of a file being written is checked (DESIGN.md, "Files and
// processes"): write_hdf5_atomically below is how a stage writes a file.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gouge::io {

class Hdf5Object {
 public:
  Hdf5Object() = default;
  Hdf5Object(hid_t id, herr_t (*close)(hid_t), std::string where);
  Hdf5Object(Hdf5Object&& o) noexcept;
  Hdf5Object& operator=(Hdf5Object&& o) noexcept;
  Hdf5Object(const Hdf5Object&) = delete;
  Hdf5Object& operator=(const Hdf5Object&) = delete;
  ~Hdf5Object();

  hid_t id() const { return id_; }
  const std::string& where() const { return where_; }
  // Closes now and throws if that fails (a file is flushed first, and both are checked):
  // the destructor closes too, but cannot report, so a writer closes explicitly.
  void close();

  // Groups (created with intermediate groups, or opened).
  Hdf5Object create_group(const std::string& name) const;
  Hdf5Object open_group(const std::string& name) const;
  bool exists(const std::string& path) const;
  std::vector<std::string> children() const;

  // Datasets: `columns` > 1 gives an N × columns dataset from row-major data.
  template <class T>
  void write(const std::string& name, const std::vector<T>& data, std::size_t columns = 1) const;
  template <class T>
  std::vector<T> read(const std::string& name) const;
  // The extents of a dataset: {N} or {N, columns}.
  std::vector<std::size_t> extents(const std::string& name) const;
  // A scalar string dataset (for texts too long to be attributes comfortably).
  void write_string(const std::string& name, const std::string& value) const;
  std::string read_string(const std::string& name) const;

  void set_attribute(const std::string& name, double value) const;
  void set_attribute(const std::string& name, std::int64_t value) const;
  void set_attribute(const std::string& name, const std::string& value) const;
  double attribute_double(const std::string& name) const;
  std::int64_t attribute_int(const std::string& name) const;
  std::string attribute_string(const std::string& name) const;
  bool has_attribute(const std::string& name) const;

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
  std::string where_;
};

// Truncates; the root carries `gouge_version`, the version of Gouge that wrote the file.
Hdf5Object create_file(const std::filesystem::path& path);
Hdf5Object open_file_read(const std::filesystem::path& path);

// Writes `target` atomically: `write` fills a temporary file beside it, which is then
// synced to disk and renamed over the target (each checked). If anything throws, the
// temporary is removed and the target is left as it was. For text and VTK files; an
// HDF5 file goes through write_hdf5_atomically.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// A text file written atomically: the stream is closed before its state is checked, so
// that a failed flush of its last buffer (a full disk) is an error, not a short file.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

// Writes the HDF5 file `target` atomically and checked: `fill` writes the file in
// memory, whose root attribute `format` is `format`; it is flushed and closed (checked);
// the folder's free space is compared with its size and a shortfall refused; it is
// written to `target`.partial (every write, the sync and the close checked), reopened
// and its `format` read back, and only then renamed over `target`. Any failure throws
// std::runtime_error naming the file and the reason, removes the partial file and
// leaves `target` as it was.
// With `finite` = Finite::required (run.h5, checkpoint.h5, fe.h5: files whose every
// number is a state or a measurement), the file is walked after `fill` and before it
// reaches the disk: a NaN or Inf in any floating-point dataset or attribute throws
// NonFiniteOutputError naming it, and `target` is left as it was. Files that mark an
// undefined value NaN by their documented format (fields, calibration, comparison) pass
// Finite::not_required.
enum class Finite { required, not_required };
void write_hdf5_atomically(const std::filesystem::path& target, const std::string& format,
                           const std::function<void(const Hdf5Object& file)>& fill,
                           Finite finite = Finite::not_required);

// A file that would have held a NaN or Inf, refused before it was written. Its message
// names the file, the dataset or attribute, and the first offending element.
class NonFiniteOutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// For the messages of readers that trust nothing: a number with enough digits to tell
// values apart ("%.10g", nan and inf as such), and a dataset's extents ("2 x 60", "of
// a scalar").
std::string message_number(double v);
std::string extents_text(const std::vector<std::size_t>& extents);

// The first NaN or Inf in an open file: "dataset /timeseries/load_work[17] = inf" or
// "attribute /summary@mu_h = nan"; empty when every floating-point number is finite.
std::string first_non_finite(const Hdf5Object& file);

// For tests of the failure paths: the n-th checked write operation from now (n >= 1;
// each create, write, delete, flush, close, the reopening that verifies a file, its
// sync and its rename count one) fails as if HDF5 or the system had failed it; 0 turns
// this off. Returns how many operations counted since the last call.
std::int64_t fail_write_operation(std::int64_t n);

}  // namespace gouge::io
