#include "hdf5_file.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace millsim::io {

namespace {

// HDF5 prints its error stack to stderr by default; millsim reports the
// failure itself, once, through the exception.
struct SilenceHdf5Errors {
  SilenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
void silence_once()
{
  static SilenceHdf5Errors silenced;
  (void)silenced;
}

hid_t check(hid_t id, const std::string& what)
{
  if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
  return id;
}

void check_status(herr_t status, const std::string& what)
{
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

template <class T>
void write_typed(hid_t parent, const std::string& name, const std::vector<T>& data, std::size_t columns, const std::string& unit, hid_t type)
{
  const hsize_t rows = columns ? data.size() / columns : 0;
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(columns)};
  Hdf5Handle space(H5Screate_simple(columns > 1 ? 2 : 1, dims, nullptr), H5Sclose, "create dataspace for " + name);
  Hdf5Handle set(H5Dcreate2(parent, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                 "create dataset " + name);
  if (!data.empty()) check_status(H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write dataset " + name);
  if (!unit.empty()) write_attribute(set.id(), "unit", unit);
}

template <class T>
void write_typed_in_blocks(hid_t parent, const std::string& name, std::size_t rows, std::size_t columns, const std::string& unit,
                           std::size_t block_rows, const RowProducer<T>& produce, hid_t type)
{
  if (columns == 0 || block_rows == 0) throw std::invalid_argument("HDF5: dataset " + name + " needs columns and blocks of rows");
  const int rank = columns > 1 ? 2 : 1;
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  Hdf5Handle file_space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "create dataspace for " + name);
  Hdf5Handle set(H5Dcreate2(parent, name.c_str(), type, file_space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                 "create dataset " + name);
  std::vector<T> buffer;
  for (std::size_t first = 0; first < rows; first += block_rows) {
    const std::size_t count = std::min(block_rows, rows - first);
    buffer.clear();
    produce(first, count, buffer);
    if (buffer.size() != count * columns)
      throw std::logic_error("HDF5: dataset " + name + ": a block of " + std::to_string(count) + " rows came with " +
                             std::to_string(buffer.size()) + " values");
    const hsize_t start[2] = {static_cast<hsize_t>(first), 0}, block[2] = {static_cast<hsize_t>(count), static_cast<hsize_t>(columns)};
    check_status(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, block, nullptr), "select rows of " + name);
    Hdf5Handle memory_space(H5Screate_simple(rank, block, nullptr), H5Sclose, "create block dataspace for " + name);
    check_status(H5Dwrite(set.id(), type, memory_space.id(), file_space.id(), H5P_DEFAULT, buffer.data()), "write dataset " + name);
  }
  if (!unit.empty()) write_attribute(set.id(), "unit", unit);
}

template <class T>
void write_scalar_attribute(hid_t object, const std::string& name, const T& value, hid_t type)
{
  Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace for attribute " + name);
  Hdf5Handle attribute(H5Acreate2(object, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                       "create attribute " + name);
  check_status(H5Awrite(attribute.id(), type, &value), "write attribute " + name);
}

}  // namespace

Hdf5Handle::Hdf5Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(check(id, what)), close_(close) {}

Hdf5Handle::Hdf5Handle(Hdf5Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}

Hdf5Handle& Hdf5Handle::operator=(Hdf5Handle&& other) noexcept
{
  std::swap(id_, other.id_);
  std::swap(close_, other.close_);
  return *this;
}

Hdf5Handle::~Hdf5Handle()
{
  if (id_ >= 0 && close_) close_(id_);
}

Hdf5Handle create_hdf5_file(const std::string& path)
{
  silence_once();
  return Hdf5Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create file " + path);
}

Hdf5Handle open_hdf5_file(const std::string& path)
{
  silence_once();
  return Hdf5Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open file " + path);
}

Hdf5Handle create_group(hid_t parent, const std::string& name)
{
  return Hdf5Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create group " + name);
}

void write_dataset(hid_t parent, const std::string& name, const std::vector<double>& data, std::size_t columns, const std::string& unit)
{
  write_typed(parent, name, data, columns, unit, H5T_NATIVE_DOUBLE);
}
void write_dataset(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data, std::size_t columns, const std::string& unit)
{
  write_typed(parent, name, data, columns, unit, H5T_NATIVE_INT32);
}
void write_dataset(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data, std::size_t columns, const std::string& unit)
{
  write_typed(parent, name, data, columns, unit, H5T_NATIVE_INT64);
}

void write_dataset_in_blocks(hid_t parent, const std::string& name, std::size_t rows, std::size_t columns, const std::string& unit,
                             std::size_t block_rows, const RowProducer<double>& produce)
{
  write_typed_in_blocks(parent, name, rows, columns, unit, block_rows, produce, H5T_NATIVE_DOUBLE);
}
void write_dataset_in_blocks(hid_t parent, const std::string& name, std::size_t rows, std::size_t columns, const std::string& unit,
                             std::size_t block_rows, const RowProducer<std::int32_t>& produce)
{
  write_typed_in_blocks(parent, name, rows, columns, unit, block_rows, produce, H5T_NATIVE_INT32);
}

void write_attribute(hid_t object, const std::string& name, double value) { write_scalar_attribute(object, name, value, H5T_NATIVE_DOUBLE); }
void write_attribute(hid_t object, const std::string& name, std::int64_t value) { write_scalar_attribute(object, name, value, H5T_NATIVE_INT64); }

void write_attribute(hid_t object, const std::string& name, const std::string& value)
{
  Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check_status(H5Tset_size(type.id(), value.size() + 1), "size string type");
  Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace for attribute " + name);
  Hdf5Handle attribute(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                       "create attribute " + name);
  check_status(H5Awrite(attribute.id(), type.id(), value.c_str()), "write attribute " + name);
}

std::vector<hsize_t> dataset_shape(hid_t parent, const std::string& path)
{
  Hdf5Handle set(H5Dopen2(parent, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
  Hdf5Handle space(H5Dget_space(set.id()), H5Sclose, "get dataspace of " + path);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank > 0 ? rank : 0));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return dims;
}

std::vector<double> read_real_dataset(hid_t parent, const std::string& path)
{
  hsize_t count = 1;
  for (hsize_t d : dataset_shape(parent, path)) count *= d;
  std::vector<double> data(count);
  Hdf5Handle set(H5Dopen2(parent, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
  if (count) check_status(H5Dread(set.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "read dataset " + path);
  return data;
}

double read_real_attribute(hid_t object, const std::string& name)
{
  Hdf5Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  double value = 0;
  check_status(H5Aread(attribute.id(), H5T_NATIVE_DOUBLE, &value), "read attribute " + name);
  return value;
}

std::string read_string_attribute(hid_t object, const std::string& name)
{
  Hdf5Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  Hdf5Handle type(H5Aget_type(attribute.id()), H5Tclose, "get type of attribute " + name);
  std::string value(H5Tget_size(type.id()), '\0');
  check_status(H5Aread(attribute.id(), type.id(), value.data()), "read attribute " + name);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

}  // namespace millsim::io
