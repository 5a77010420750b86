#include "xdmf.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "mitralsph/io/result_writer.hpp"

namespace mitralsph {

namespace {

void dataItem(std::ostringstream& out, const std::string& h5name, const std::string& group,
              const char* dataset, std::uint64_t n, int cols, const char* number_type,
              int precision) {
  out << "      <DataItem Dimensions=\"" << n;
  if (cols > 0) out << ' ' << cols;
  out << "\" NumberType=\"" << number_type << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
      << h5name << ':' << group << '/' << dataset << "</DataItem>\n";
}

void attribute(std::ostringstream& out, const std::string& h5name, const std::string& group,
               const char* name, const char* type, std::uint64_t n, int cols,
               const char* number_type, int precision) {
  out << "     <Attribute Name=\"" << name << "\" AttributeType=\"" << type
      << "\" Center=\"Node\">\n";
  dataItem(out, h5name, group, name, n, cols, number_type, precision);
  out << "     </Attribute>\n";
}

std::string xmlEscape(const std::string& s) {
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
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::filesystem::path xdmfPathFor(const std::filesystem::path& h5) {
  std::filesystem::path x = h5;
  x.replace_extension(".xmf");
  return x;
}

void writeXdmf(const std::filesystem::path& h5, const std::vector<XdmfFrame>& frames) {
  const std::string h5name = xmlEscape(h5.filename().string());
  std::ostringstream out;
  out.precision(17);
  out << "<?xml version=\"1.0\" ?>\n"
      << "<Xdmf Version=\"3.0\">\n"
      << " <Domain>\n"
      << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfFrame& f : frames) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", f.index);
    const std::string group = std::string("/snapshots/") + name;
    out << "   <Grid Name=\"frame_" << name << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << f.time << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << f.particles
        << "\" NodesPerElement=\"1\"/>\n"
        << "    <Geometry GeometryType=\"XY\">\n";
    dataItem(out, h5name, group, "position", f.particles, 2, "Float", 8);
    out << "    </Geometry>\n";
    attribute(out, h5name, group, "velocity", "Vector", f.particles, 2, "Float", 8);
    attribute(out, h5name, group, "pressure", "Scalar", f.particles, 0, "Float", 8);
    attribute(out, h5name, group, "density", "Scalar", f.particles, 0, "Float", 8);
    attribute(out, h5name, group, "kind", "Scalar", f.particles, 0, "Int", 4);
    attribute(out, h5name, group, "id", "Scalar", f.particles, 0, "Int", 8);
    if (f.stress) attribute(out, h5name, group, "stress", "Matrix", f.particles, 4, "Float", 8);
    out << "   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";

  const std::filesystem::path target = xdmfPathFor(h5);
  std::filesystem::path tmp = target;
  tmp += ".tmp";
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    file << out.str();
    file.close();
    if (!file) throw std::runtime_error("cannot write XDMF sidecar '" + tmp.string() + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec)
    throw std::runtime_error("cannot rename XDMF sidecar to '" + target.string() +
                             "': " + ec.message());
}

}  // namespace mitralsph
