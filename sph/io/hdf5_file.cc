#include "sph/io/hdf5_file.h"

#include <stdexcept>

namespace caisson::sph::io {

namespace {

void check(herr_t status, const std::string& what) {
  if (status < 0)
    throw std::runtime_error("HDF5: " + what + " failed");
}

template <class T>
void write_raw(const Hdf5Handle& where, const std::string& name, const T* data, hsize_t n,
               hsize_t width, hid_t file_type, hid_t mem_type) {
  const hsize_t dims[2] = {n, width};
  const hid_t space = H5Screate_simple(width > 1 ? 2 : 1, dims, nullptr);
  const hid_t ds =
      H5Dcreate2(where.id(), name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) {
    H5Sclose(space);
    throw std::runtime_error("HDF5: cannot create dataset '" + name + "'");
  }
  if (n > 0)
    check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing '" + name + "'");
  H5Dclose(ds);
  H5Sclose(space);
}

/// Opens dataset `name`, returns its (rows, width) and reads it into `out` (resized).
template <class T>
void read_raw(const Hdf5Handle& where, const std::string& name, std::vector<T>& out,
              hsize_t expected_width, hid_t mem_type, hsize_t& rows) {
  const hid_t ds = H5Dopen2(where.id(), name.c_str(), H5P_DEFAULT);
  if (ds < 0)
    throw std::runtime_error("HDF5: dataset '" + name + "' not found");
  const hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  const hsize_t width = rank > 1 ? dims[1] : 1;
  if (width != expected_width) {
    H5Dclose(ds);
    throw std::runtime_error("HDF5: dataset '" + name + "' has " + std::to_string(width) +
                             " components, expected " + std::to_string(expected_width));
  }
  rows = dims[0];
  out.resize(static_cast<std::size_t>(rows * width));
  if (rows > 0)
    check(H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
          "reading '" + name + "'");
  H5Dclose(ds);
}

} // namespace

Hdf5Handle& Hdf5Handle::operator=(Hdf5Handle&& o) noexcept {
  if (this != &o) {
    this->~Hdf5Handle();
    id_ = o.id_;
    file_ = o.file_;
    o.id_ = -1;
  }
  return *this;
}

Hdf5Handle::~Hdf5Handle() {
  if (id_ >= 0) {
    if (file_)
      H5Fclose(id_);
    else
      H5Oclose(id_); // a group or a dataset
  }
  id_ = -1;
}

void silence_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Hdf5Handle Hdf5Handle::create_file(const std::string& path) {
  silence_hdf5_errors();
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0)
    throw std::runtime_error("HDF5: cannot create '" + path + "'");
  return Hdf5Handle(f, true);
}

Hdf5Handle Hdf5Handle::open_file(const std::string& path) {
  silence_hdf5_errors();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw std::runtime_error("HDF5: cannot open '" + path + "'");
  return Hdf5Handle(f, true);
}

Hdf5Handle Hdf5Handle::create_group(const std::string& name) const {
  const hid_t g = H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0)
    throw std::runtime_error("HDF5: cannot create group '" + name + "'");
  return Hdf5Handle(g, false);
}

Hdf5Handle Hdf5Handle::open_group(const std::string& name) const {
  const hid_t g = H5Gopen2(id_, name.c_str(), H5P_DEFAULT);
  if (g < 0)
    throw std::runtime_error("HDF5: group '" + name + "' not found");
  return Hdf5Handle(g, false);
}

bool Hdf5Handle::has(const std::string& name) const {
  return H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0;
}

void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<double>& a) {
  write_raw(where, name, a.data(), a.size(), 1, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
void write_array(const Hdf5Handle& where, const std::string& name,
                 const std::vector<std::int64_t>& a) {
  write_raw(where, name, a.data(), a.size(), 1, H5T_STD_I64LE, H5T_NATIVE_INT64);
}
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<char>& a) {
  write_raw(where, name, a.data(), a.size(), 1, H5T_STD_I8LE, H5T_NATIVE_CHAR);
}
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<int>& a) {
  write_raw(where, name, a.data(), a.size(), 1, H5T_STD_I32LE, H5T_NATIVE_INT);
}

void write_table(const Hdf5Handle& where, const std::string& name, const std::vector<double>& a,
                 std::size_t width) {
  if (width == 0 || a.size() % width != 0)
    throw std::invalid_argument("write_table: '" + name + "' has " + std::to_string(a.size()) +
                                " values, not rows of " + std::to_string(width));
  write_raw(where, name, a.data(), a.size() / width, width, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
void write_table(const Hdf5Handle& where, const std::string& name, const std::vector<int>& a,
                 std::size_t width) {
  if (width == 0 || a.size() % width != 0)
    throw std::invalid_argument("write_table: '" + name + "' has " + std::to_string(a.size()) +
                                " values, not rows of " + std::to_string(width));
  write_raw(where, name, a.data(), a.size() / width, width, H5T_STD_I32LE, H5T_NATIVE_INT);
}

template <int dim>
void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<Vec<dim>>& a,
                 int width) {
  const auto w = static_cast<std::size_t>(width < dim ? dim : width);
  std::vector<double> flat(a.size() * w, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < dim; ++d)
      flat[i * w + static_cast<std::size_t>(d)] = a[i][d];
  write_raw(where, name, flat.data(), a.size(), w, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void write_array(const Hdf5Handle& where, const std::string& name, const std::vector<Tensor3>& a) {
  std::vector<double> flat(a.size() * 9);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        flat[i * 9 + static_cast<std::size_t>(3 * r + c)] = a[i](r, c);
  write_raw(where, name, flat.data(), a.size(), 9, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void read_array(const Hdf5Handle& where, const std::string& name, std::vector<double>& a) {
  hsize_t rows = 0;
  read_raw(where, name, a, 1, H5T_NATIVE_DOUBLE, rows);
}
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<std::int64_t>& a) {
  hsize_t rows = 0;
  read_raw(where, name, a, 1, H5T_NATIVE_INT64, rows);
}
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<char>& a) {
  hsize_t rows = 0;
  read_raw(where, name, a, 1, H5T_NATIVE_CHAR, rows);
}
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<int>& a) {
  hsize_t rows = 0;
  read_raw(where, name, a, 1, H5T_NATIVE_INT, rows);
}

template <int dim>
void read_array(const Hdf5Handle& where, const std::string& name, std::vector<Vec<dim>>& a) {
  std::vector<double> flat;
  hsize_t rows = 0;
  read_raw(where, name, flat, dim, H5T_NATIVE_DOUBLE, rows);
  a.resize(static_cast<std::size_t>(rows));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < dim; ++d)
      a[i][d] = flat[i * dim + static_cast<std::size_t>(d)];
}

void read_array(const Hdf5Handle& where, const std::string& name, std::vector<Tensor3>& a) {
  std::vector<double> flat;
  hsize_t rows = 0;
  read_raw(where, name, flat, 9, H5T_NATIVE_DOUBLE, rows);
  a.resize(static_cast<std::size_t>(rows));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        a[i](r, c) = flat[i * 9 + static_cast<std::size_t>(3 * r + c)];
}

void write_attribute(const Hdf5Handle& where, const std::string& name, double value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr =
      H5Acreate2(where.id(), name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "writing attribute '" + name + "'");
  H5Aclose(attr);
  H5Sclose(space);
}

double read_attribute(const Hdf5Handle& where, const std::string& name) {
  const hid_t attr = H5Aopen(where.id(), name.c_str(), H5P_DEFAULT);
  if (attr < 0)
    throw std::runtime_error("HDF5: attribute '" + name + "' not found");
  double v = 0;
  check(H5Aread(attr, H5T_NATIVE_DOUBLE, &v), "reading attribute '" + name + "'");
  H5Aclose(attr);
  return v;
}

void write_attribute(const Hdf5Handle& where, const std::string& name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(where.id(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(attr, type, value.c_str()), "writing attribute '" + name + "'");
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

std::string read_string_attribute(const Hdf5Handle& where, const std::string& name) {
  const hid_t attr = H5Aopen(where.id(), name.c_str(), H5P_DEFAULT);
  if (attr < 0)
    throw std::runtime_error("HDF5: attribute '" + name + "' not found");
  const hid_t type = H5Aget_type(attr);
  const std::size_t size = H5Tget_size(type);
  std::string s(size, '\0');
  check(H5Aread(attr, type, s.data()), "reading attribute '" + name + "'");
  H5Tclose(type);
  H5Aclose(attr);
  while (!s.empty() && s.back() == '\0')
    s.pop_back();
  return s;
}

template void write_array<2>(const Hdf5Handle&, const std::string&, const std::vector<Vec<2>>&,
                             int);
template void write_array<3>(const Hdf5Handle&, const std::string&, const std::vector<Vec<3>>&,
                             int);
template void read_array<2>(const Hdf5Handle&, const std::string&, std::vector<Vec<2>>&);
template void read_array<3>(const Hdf5Handle&, const std::string&, std::vector<Vec<3>>&);

} // namespace caisson::sph::io
