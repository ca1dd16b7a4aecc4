#include "results_writer.hpp"

#include "atomic_file.hpp"
#include "hdf5_file.hpp"

#include <cstdio>
#include <sstream>

namespace millsim::io {

namespace fs = std::filesystem;

std::string frame_file_name(std::size_t index)
{
  char name[64];
  std::snprintf(name, sizeof name, "frames/frame_%06zu.h5", index);
  return name;
}

namespace {

std::string frame_group_name(std::size_t index)
{
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", index);
  return name;
}

std::string data_item(const std::string& file, const std::string& path, std::size_t rows, int columns, bool integer)
{
  std::ostringstream x;
  x << "<DataItem Dimensions=\"" << rows << (columns > 1 ? " " + std::to_string(columns) : "") << "\" NumberType=\""
    << (integer ? "Int\" Precision=\"4" : "Float\" Precision=\"8") << "\" Format=\"HDF\">" << file << ":" << path << "</DataItem>";
  return x.str();
}

// A deferred field a block of rows at a time; `values` names the Field
// member its rows go into (Field::values or Field::integers).
template <class T>
void write_deferred(hid_t group, const Field& field, std::vector<T> Field::*values)
{
  Field block;
  block.components = field.components;
  write_dataset_in_blocks(group, field.name, field.rows, static_cast<std::size_t>(field.components), field.unit, frame_block_rows,
                          RowProducer<T>([&](std::size_t first, std::size_t count, std::vector<T>& out) {
                            (block.*values).swap(out);  // the producer fills the writer's buffer
                            field.fill_rows(first, count, block);
                            (block.*values).swap(out);
                          }));
}

// One field as a dataset of `group`.
void write_field(hid_t group, const Field& field)
{
  const auto columns = static_cast<std::size_t>(field.components);
  if (field.is_deferred() && field.is_integer())
    write_deferred(group, field, &Field::integers);
  else if (field.is_deferred())
    write_deferred(group, field, &Field::values);
  else if (field.is_integer())
    write_dataset(group, field.name, field.integers, columns, field.unit);
  else
    write_dataset(group, field.name, field.values, columns, field.unit);
}

// Writes each field into `group` and returns their XDMF <Attribute> elements.
std::string write_fields(hid_t group, const std::vector<Field>& fields, const std::string& file, const std::string& path,
                         const char* center)
{
  std::string text;
  for (const auto& field : fields) {
    write_field(group, field);
    text += "        <Attribute Name=\"" + field.name + "\" AttributeType=\"" + (field.components == 3 ? "Vector" : "Scalar") +
            "\" Center=\"" + center + "\">\n          " +
            data_item(file, path + "/" + field.name, field.entity_count(), field.components, field.is_integer()) +
            "\n        </Attribute>\n";
  }
  return text;
}

}  // namespace

ResultsWriter::ResultsWriter(fs::path run_directory, std::string millsim_version)
    : directory_(std::move(run_directory)), version_(std::move(millsim_version))
{
  fs::create_directories(directory_ / "frames");
}

void ResultsWriter::write(const ResultsFrame& frame)
{
  const std::size_t index = frames_.size();
  const std::string file = frame_file_name(index);
  std::ostringstream grids;
  write_atomically(directory_ / file, [&](const fs::path& temporary) {
    Hdf5Handle h5 = create_hdf5_file(temporary.string());
    write_attribute(h5.id(), "time", frame.time);
    write_attribute(h5.id(), "step", static_cast<std::int64_t>(frame.step));
    for (const auto& points : frame.point_sets) {
      Hdf5Handle group = create_group(h5.id(), points.name);
      if (points.deferred_positions.is_deferred()) {
        Field position = points.deferred_positions;
        position.name = "position";
        position.unit = "m";
        write_field(group.id(), position);
      } else {
        write_dataset(group.id(), "position", points.positions, 3, "m");
      }
      const std::string g = "/" + points.name;
      std::string topology;
      if (!points.tetrahedra.empty()) {
        const std::size_t cells = points.tetrahedra.size() / 4;
        write_dataset(group.id(), "tetrahedra", points.tetrahedra, 4, "");
        topology = "<Topology TopologyType=\"Tetrahedron\" NumberOfElements=\"" + std::to_string(cells) + "\">\n          " +
                   data_item(file, g + "/tetrahedra", cells, 4, true);
      } else {
        // Polyvertex topology with explicit connectivity (point i is vertex
        // i), which every XDMF reader accepts.
        write_dataset_in_blocks(group.id(), "connectivity", points.size(), 1, "", frame_block_rows,
                                RowProducer<std::int32_t>([](std::size_t first, std::size_t count, std::vector<std::int32_t>& out) {
                                  for (std::size_t i = first; i < first + count; ++i) out.push_back(static_cast<std::int32_t>(i));
                                }));
        topology = "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(points.size()) +
                   "\" NodesPerElement=\"1\">\n          " + data_item(file, g + "/connectivity", points.size(), 1, true);
      }
      const std::string attributes = write_fields(group.id(), points.point_fields, file, g, "Node") +
                                     write_fields(group.id(), points.cell_fields, file, g, "Cell");
      if (points.size() == 0) continue;  // an empty grid confuses ParaView
      grids << "      <Grid Name=\"" << points.name << "\" GridType=\"Uniform\">\n"
            << "        " << topology << "\n        </Topology>\n"
            << "        <Geometry GeometryType=\"XYZ\">\n          " << data_item(file, g + "/position", points.size(), 3, false)
            << "\n        </Geometry>\n"
            << attributes << "      </Grid>\n";
    }
    if (!frame.meshes.empty()) {
      Hdf5Handle meshes = create_group(h5.id(), "meshes");
      for (const auto& mesh : frame.meshes) {
        Hdf5Handle group = create_group(meshes.id(), mesh.name);
        write_dataset(group.id(), "vertices", mesh.vertices, 3, "m");
        write_dataset(group.id(), "triangles", mesh.triangles, 3, "");
        const std::string g = "/meshes/" + mesh.name;
        const std::string attributes = write_fields(group.id(), mesh.cell_fields, file, g, "Cell");
        grids << "      <Grid Name=\"" << mesh.name << "\" GridType=\"Uniform\">\n"
              << "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << mesh.triangles.size() / 3 << "\">\n          "
              << data_item(file, g + "/triangles", mesh.triangles.size() / 3, 3, true) << "\n        </Topology>\n"
              << "        <Geometry GeometryType=\"XYZ\">\n          " << data_item(file, g + "/vertices", mesh.vertices.size() / 3, 3, false)
              << "\n        </Geometry>\n"
              << attributes << "      </Grid>\n";
      }
    }
  });
  frames_.push_back({frame.time, frame.step, grids.str()});
  write_index();
  write_xdmf();
}

void ResultsWriter::set_index_group(const std::string& name, std::vector<Field> fields)
{
  for (auto& group : index_groups_)
    if (group.first == name) {
      group.second = std::move(fields);
      return;
    }
  index_groups_.emplace_back(name, std::move(fields));
}

void ResultsWriter::write_index() const
{
  write_atomically(directory_ / "results.h5", [&](const fs::path& temporary) {
    Hdf5Handle h5 = create_hdf5_file(temporary.string());
    write_attribute(h5.id(), "millsim_version", version_);
    write_attribute(h5.id(), "layout",
                    std::string("/frames/NNNNNN links to frames/frame_NNNNNN.h5 (one per output time); /time and /step list them"));
    std::vector<double> times;
    std::vector<std::int64_t> steps;
    for (const auto& f : frames_) {
      times.push_back(f.time);
      steps.push_back(f.step);
    }
    write_dataset(h5.id(), "time", times, 1, "s");
    write_dataset(h5.id(), "step", steps, 1, "");
    for (const auto& [name, fields] : index_groups_) {
      Hdf5Handle extra = create_group(h5.id(), name);
      write_fields(extra.id(), fields, "", "", "");  // not in the XDMF
    }
    Hdf5Handle group = create_group(h5.id(), "frames");
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const std::string target = frame_file_name(i);
      if (H5Lcreate_external(target.c_str(), "/", group.id(), frame_group_name(i).c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
        throw std::runtime_error("HDF5: cannot link " + target + " into results.h5");
    }
  });
}

void ResultsWriter::write_xdmf() const
{
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
    << "    <Grid Name=\"millsim\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& f : frames_)
    x << "     <Grid Name=\"step_" << f.step << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n      <Time Value=\"" << f.time
      << "\"/>\n"
      << f.xdmf_grids << "     </Grid>\n";
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_text_atomically(directory_ / "results.xdmf", x.str());
}

}  // namespace millsim::io
