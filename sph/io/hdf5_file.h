#pragma once
/// @file
/// Thin RAII wrappers over the HDF5 C API (the OpenMPI build of HDF5, used serially), and the
/// typed array I/O the particle output and the checkpoints share.  Vectors of Eigen vectors are
/// stored as N x dim datasets, 3x3 tensors as N x 9, scalars as N.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sph/core/types.h"

namespace caisson::sph::io {

/// Turns HDF5's own error report (the HDF5-DIAG trace on stderr) off for this thread: every
/// failure becomes an exception whose message names the file or dataset.  Opening or creating
/// a file calls it.
void silence_hdf5_errors();

/// An open HDF5 file, group or dataset (closes on destruction).
class Hdf5Handle {
public:
  Hdf5Handle() = default;
  explicit Hdf5Handle(hid_t id, bool is_file)
      : id_(id)
      , file_(is_file) {}
  Hdf5Handle(Hdf5Handle&& o) noexcept
      : id_(o.id_)
      , file_(o.file_) {
    o.id_ = -1;
  }
  Hdf5Handle& operator=(Hdf5Handle&& o) noexcept;
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  ~Hdf5Handle();

  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

  /// Creates (truncates) a file.
  static Hdf5Handle create_file(const std::string& path);
  /// Opens a file read-only.
  static Hdf5Handle open_file(const std::string& path);
  /// Creates a group below this file or group.
  Hdf5Handle create_group(const std::string& name) const;
  /// Opens a group below this file or group.
  Hdf5Handle open_group(const std::string& name) const;
  /// Whether a link of that name exists here.
  bool has(const std::string& name) const;

private:
  hid_t id_ = -1;
  bool file_ = false;
};

/// Writes a dataset `name` below `where`.  Vectors of Vec<dim> become N x width with the extra
/// components (width > dim) set to 0, so that 2D vectors can be written as 3-component vectors.
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<double>& a);
void write_array(const Hdf5Handle& where, const std::string& name,
                 const std::vector<std::int64_t>& a);
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<char>& a);
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<int>& a);
template <int dim>
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<Vec<dim>>& a,
                 int width = dim);
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<Tensor3>& a);
/// Writes `a` as a dataset of a.size() / width rows and `width` columns (a 1D dataset if width
/// is 1); throws std::invalid_argument unless width divides a.size().
void write_table(const Hdf5Handle& where, const std::string& name, const std::vector<double>& a,
                 std::size_t width);
void write_table(const Hdf5Handle& where, const std::string& name, const std::vector<int>& a,
                 std::size_t width);

/// Reads a dataset written by write_array (exact round trip; width must equal dim for Vec).
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<double>& a);
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<std::int64_t>& a);
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<char>& a);
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<int>& a);
template <int dim>
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<Vec<dim>>& a);
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<Tensor3>& a);

/// Scalar attributes on a file or group.
void write_attribute(const Hdf5Handle& where, const std::string& name, double value);
double read_attribute(const Hdf5Handle& where, const std::string& name);
void write_attribute(const Hdf5Handle& where, const std::string& name, const std::string& value);
std::string read_string_attribute(const Hdf5Handle& where, const std::string& name);

/// Number of components per particle of the array type (for the XDMF index).
inline int components(const std::vector<double>&) {
  return 1;
}
inline int components(const std::vector<std::int64_t>&) {
  return 1;
}
inline int components(const std::vector<char>&) {
  return 1;
}
inline int components(const std::vector<int>&) {
  return 1;
}
template <int dim>
int components(const std::vector<Vec<dim>>&) {
  return dim;
}
inline int components(const std::vector<Tensor3>&) {
  return 9;
}

} // namespace caisson::sph::io
