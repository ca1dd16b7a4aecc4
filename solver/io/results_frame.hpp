#pragma once
// Host-side snapshot of everything one output time writes to results.h5:
// point sets (particles; fluid nodes with their tetrahedra) and triangle meshes, each with
// named fields.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace millsim::io {

struct Field {
  std::string name;  // "velocity"
  std::string unit;  // "m/s"
  int components = 1;  // 1 (scalar) or 3 (vector)
  std::vector<double> values;          // real fields, entity-major
  std::vector<std::int32_t> integers;  // integer fields (ids, material indices)
  // Set for a large field whose values are produced only while it is written,
  // a block of rows at a time: fill_rows(first, count, out) puts rows first ..
  // first + count − 1 into `values` (or, with `integer`, `integers`) of
  // `out`. So writing a frame holds one block of one field, not the fields.
  std::function<void(std::size_t first, std::size_t count, Field& out)> fill_rows;
  std::size_t rows = 0;  // entities of a deferred field
  bool integer = false;  // a deferred field's type

  bool is_deferred() const { return static_cast<bool>(fill_rows); }
  bool is_integer() const { return is_deferred() ? integer : values.empty() && !integers.empty(); }
  std::size_t entity_count() const
  {
    return is_deferred() ? rows : (is_integer() ? integers.size() : values.size()) / static_cast<std::size_t>(components);
  }
};

// Rows per block of a deferred field (16 384: 384 kB of a vector field).
constexpr std::size_t frame_block_rows = 16384;

struct PointSet {
  std::string name;                // HDF5 group and ParaView block name
  std::vector<double> positions;   // m, 3 per point
  // For a large set, positions empty and this deferred field ("position",
  // m, 3 components) instead.
  Field deferred_positions;
  std::vector<Field> point_fields;
  // A mesh of the points (the fluid's): 4 point indices per tetrahedron, with
  // one value (or vector) per tetrahedron in cell_fields. Empty: the points
  // are written as vertices only (particles).
  std::vector<std::int32_t> tetrahedra;
  std::vector<Field> cell_fields;
  std::size_t size() const { return deferred_positions.is_deferred() ? deferred_positions.rows : positions.size() / 3; }
};

struct MeshSnapshot {
  std::string name;
  std::vector<double> vertices;          // m, 3 per vertex
  std::vector<std::int32_t> triangles;   // 3 vertex indices per triangle
  std::vector<Field> cell_fields;        // one value (or vector) per triangle
};

struct ResultsFrame {
  double time = 0;  // s
  long long step = 0;
  std::vector<PointSet> point_sets;
  std::vector<MeshSnapshot> meshes;
};

}  // namespace millsim::io
