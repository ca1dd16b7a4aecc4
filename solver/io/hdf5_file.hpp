#pragma once
// A thin RAII layer over the HDF5 C API: the handful of calls millsim's
// writers and tests need, with failures turned into exceptions.

#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace millsim::io {

class Hdf5Handle {
public:
  Hdf5Handle() = default;
  Hdf5Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what);
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  Hdf5Handle(Hdf5Handle&& other) noexcept;
  Hdf5Handle& operator=(Hdf5Handle&& other) noexcept;
  ~Hdf5Handle();
  hid_t id() const { return id_; }

private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

Hdf5Handle create_hdf5_file(const std::string& path);
Hdf5Handle open_hdf5_file(const std::string& path);  // read-only
Hdf5Handle create_group(hid_t parent, const std::string& name);

// Datasets of shape {rows} or {rows, columns}, with a "unit" attribute.
void write_dataset(hid_t parent, const std::string& name, const std::vector<double>& data, std::size_t columns, const std::string& unit);
void write_dataset(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data, std::size_t columns, const std::string& unit);
void write_dataset(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data, std::size_t columns, const std::string& unit);

// The same dataset of rows × columns written block_rows rows at a time, in
// order: produce(first, count, buffer) puts count × columns values (rows
// first .. first + count − 1) into buffer, whose storage is reused.
template <class T>
using RowProducer = std::function<void(std::size_t first, std::size_t count, std::vector<T>& buffer)>;
void write_dataset_in_blocks(hid_t parent, const std::string& name, std::size_t rows, std::size_t columns, const std::string& unit,
                             std::size_t block_rows, const RowProducer<double>& produce);
void write_dataset_in_blocks(hid_t parent, const std::string& name, std::size_t rows, std::size_t columns, const std::string& unit,
                             std::size_t block_rows, const RowProducer<std::int32_t>& produce);

void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, std::int64_t value);
void write_attribute(hid_t object, const std::string& name, const std::string& value);

// Reading, for tests and restarts.
std::vector<hsize_t> dataset_shape(hid_t parent, const std::string& path);
std::vector<double> read_real_dataset(hid_t parent, const std::string& path);
double read_real_attribute(hid_t object, const std::string& name);
std::string read_string_attribute(hid_t object, const std::string& name);

}  // namespace millsim::io
