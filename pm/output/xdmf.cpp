// XDMF sidecar text and its atomic replacement (see xdmf.hpp).
#include "xdmf.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

#include "run_layout.hpp"

namespace pm {

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// <DataItem> referencing one HDF5 dataset.
std::string data_item(const std::string& dims, const char* number_type, int precision,
                      const std::string& h5, const std::string& dataset) {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + number_type + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" + dataset + "</DataItem>";
}

} // namespace

std::string xdmf_document(const std::string& h5_file_name, std::size_t particle_count, int dim,
                          const std::vector<XdmfFrame>& frames) {
  const std::string h5 = xml_escape(h5_file_name);
  const std::string n = std::to_string(particle_count);
  const std::string vector_dims = n + " " + std::to_string(dim);
  const std::string lattice = run_layout::lattice;
  std::string x;
  x += "<?xml version=\"1.0\" ?>\n";
  x += "<Xdmf Version=\"3.0\">\n <Domain>\n";
  x += "  <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::string frame = run_layout::frame_path(k);
    // Geometry and node arrays, shared by both grids of the frame (the same HDF5 datasets).
    auto geometry_and_arrays = [&](const std::string& indent) {
      x += indent + "<Geometry GeometryType=\"" + (dim == 2 ? "XY" : "XYZ") + "\">\n" + indent +
           " " + data_item(vector_dims, "Float", 8, h5, frame + "/positions") + "\n" + indent +
           "</Geometry>\n";
      auto attribute = [&](const char* name, const char* type, const std::string& dims,
                           const char* number_type, int precision, const std::string& dataset) {
        x += indent + "<Attribute Name=\"" + name + "\" AttributeType=\"" + type +
             "\" Center=\"Node\">\n" + indent + " " +
             data_item(dims, number_type, precision, h5, dataset) + "\n" + indent +
             "</Attribute>\n";
      };
      attribute("velocity", "Vector", vector_dims, "Float", 8, frame + "/velocities");
      attribute("force", "Vector", vector_dims, "Float", 8, frame + "/forces");
      attribute("damage", "Scalar", n, "Float", 8, frame + "/damage");
      attribute("phase", "Scalar", n, "UChar", 1, lattice + "/phase");
      attribute("fragment", "Scalar", n, "UInt", 4, frame + "/" + run_layout::fragment);
    };
    x += "   <Grid Name=\"frame_" + run_layout::frame_name(k) +
         "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    x += "    <Time Value=\"" + number(frames[k].time) + "\"/>\n";
    x += "    <Grid Name=\"particles\" GridType=\"Uniform\">\n";
    x += "     <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n +
         "\" NodesPerElement=\"1\">\n      " +
         data_item(n, "UInt", 4, h5, lattice + "/" + run_layout::vertex_cells) +
         "\n     </Topology>\n";
    geometry_and_arrays("     ");
    x += "    </Grid>\n";
    if (frames[k].intact_bonds > 0) {
      const std::string bonds = std::to_string(frames[k].intact_bonds);
      x += "    <Grid Name=\"bonds\" GridType=\"Uniform\">\n";
      x += "     <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + bonds +
           "\" NodesPerElement=\"2\">\n      " +
           data_item(bonds + " 2", "UInt", 4, h5, frame + "/" + run_layout::intact_bonds) +
           "\n     </Topology>\n";
      geometry_and_arrays("     ");
      x += "    </Grid>\n";
    }
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp";
  auto failure = [&](const std::string& what) {
    return std::runtime_error(path + ": " + what + " (" + std::strerror(errno) + ")");
  };
  // A fresh temporary, never through a symlink planted at its name (rename then replaces a
  // symlink at `path` itself, not the file it points to).
  ::unlink(temp.c_str());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  std::FILE* f = fd < 0 ? nullptr : ::fdopen(fd, "w");
  if (fd >= 0 && !f)
    ::close(fd);
  if (!f)
    throw failure("cannot create temporary file " + temp);
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    const auto error = failure("cannot write temporary file " + temp);
    std::remove(temp.c_str());
    throw error;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const auto error = failure("cannot rename " + temp + " into place");
    std::remove(temp.c_str());
    throw error;
  }
}

} // namespace pm
