#include "hdf5_util.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace mitralsph::h5 {

namespace {

struct ErrorWalk {
  std::vector<std::string> lines;
};

herr_t collectError(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  auto* walk = static_cast<ErrorWalk*>(data);
  std::string line = err->desc != nullptr ? err->desc : "";
  for (char& c : line)
    if (c == '\n') c = ' ';
  char minor[256] = {0};
  if (H5Eget_msg(err->min_num, nullptr, minor, sizeof minor) > 0 && minor[0] != '\0')
    line += std::string(line.empty() ? "" : " (") + minor + (line.empty() ? "" : ")");
  if (!line.empty()) walk->lines.push_back(std::move(line));
  return 0;
}

Handle stringType() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

std::string readString(hid_t obj, bool attribute, const std::filesystem::path& path) {
  Handle ftype(attribute ? H5Aget_type(obj) : H5Dget_type(obj), H5Tclose);
  checkId(ftype.get(), "cannot read string type", path);
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    throw std::runtime_error("expected a string in '" + path.string() + "'");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle mtype = stringType();
    char* s = nullptr;
    herr_t st = attribute ? H5Aread(obj, mtype.get(), &s)
                          : H5Dread(obj, mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &s);
    checkOk(st, "cannot read string", path);
    std::string out = s != nullptr ? s : "";
    H5free_memory(s);
    return out;
  }
  // Fixed-length strings, as other tools may write them.
  const size_t n = H5Tget_size(ftype.get());
  std::string out(n, '\0');
  Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mtype.get(), n);
  herr_t st = attribute ? H5Aread(obj, mtype.get(), out.data())
                        : H5Dread(obj, mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  checkOk(st, "cannot read string", path);
  out.resize(std::strlen(out.c_str()));
  return out;
}

}  // namespace

std::string errorMessage() {
  ErrorWalk walk;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collectError, &walk);
  H5Eclear2(H5E_DEFAULT);
  std::string out;
  // The innermost entries say what went wrong (errno text, "truncated file", ...); the outer
  // ones only repeat which API call failed.
  const size_t keep = std::min<size_t>(walk.lines.size(), 3);
  for (size_t k = 0; k < keep; ++k) out += (k ? "; " : "") + walk.lines[k];
  return out.empty() ? "unknown HDF5 error" : out;
}

void fail(const std::string& what, const std::filesystem::path& path) {
  throw std::runtime_error(what + " '" + path.string() + "': " + errorMessage());
}

Handle fileAccess() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5Pset_file_locking(fapl.get(), false, true);
  return fapl;
}

Handle createFile(const std::filesystem::path& path) {
  Handle fapl = fileAccess();
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  return Handle(checkId(f, "cannot create HDF5 file", path), H5Fclose);
}

Handle openFile(const std::filesystem::path& path, bool write) {
  Handle fapl = fileAccess();
  hid_t f = H5Fopen(path.c_str(), write ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl.get());
  return Handle(checkId(f, "cannot open HDF5 file", path), H5Fclose);
}

void syncFile(hid_t file, const std::filesystem::path& path) {
  int* fd = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, reinterpret_cast<void**>(&fd)) < 0 || fd == nullptr)
    fail("cannot get the file descriptor of", path);
  if (::fsync(*fd) != 0)
    throw std::runtime_error("fsync failed for '" + path.string() + "': " + std::strerror(errno));
}

Handle openGroup(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  hid_t g = H5Gopen2(loc, name.c_str(), H5P_DEFAULT);
  return Handle(checkId(g, ("cannot open group " + name + " in").c_str(), path), H5Gclose);
}

Handle createGroup(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  hid_t g = H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  return Handle(checkId(g, ("cannot create group " + name + " in").c_str(), path), H5Gclose);
}

bool exists(hid_t loc, const std::string& name) {
  const htri_t r = H5Lexists(loc, name.c_str(), H5P_DEFAULT);
  if (r < 0) H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

bool hasAttribute(hid_t obj, const char* name) {
  const htri_t r = H5Aexists(obj, name);
  if (r < 0) H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

void writeStringAttribute(hid_t obj, const char* name, const std::string& value,
                          const std::filesystem::path& path) {
  if (hasAttribute(obj, name)) checkOk(H5Adelete(obj, name), "cannot replace attribute", path);
  Handle type = stringType();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  checkId(a.get(), (std::string("cannot create attribute ") + name + " in").c_str(), path);
  const char* s = value.c_str();
  checkOk(H5Awrite(a.get(), type.get(), &s), "cannot write attribute", path);
}

std::string readStringAttribute(hid_t obj, const char* name, const std::filesystem::path& path) {
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  checkId(a.get(), (std::string("cannot open attribute ") + name + " in").c_str(), path);
  return readString(a.get(), true, path);
}

void writeScalarAttribute(hid_t obj, const char* name, hid_t mem_type, hid_t file_type,
                          const void* value, const std::filesystem::path& path) {
  Handle a;
  if (hasAttribute(obj, name)) {
    a = Handle(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  } else {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    a = Handle(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  }
  checkId(a.get(), (std::string("cannot create attribute ") + name + " in").c_str(), path);
  checkOk(H5Awrite(a.get(), mem_type, value), "cannot write attribute", path);
}

void readScalarAttribute(hid_t obj, const char* name, hid_t mem_type, void* value,
                         const std::filesystem::path& path) {
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  checkId(a.get(), (std::string("cannot open attribute ") + name + " in").c_str(), path);
  checkOk(H5Aread(a.get(), mem_type, value), "cannot read attribute", path);
}

void writeStringDataset(hid_t loc, const char* name, const std::string& value,
                        const std::filesystem::path& path) {
  Handle type = stringType();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle d(H5Dcreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Dclose);
  checkId(d.get(), (std::string("cannot create dataset ") + name + " in").c_str(), path);
  const char* s = value.c_str();
  checkOk(H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &s), "cannot write dataset",
          path);
}

std::string readStringDataset(hid_t loc, const char* name, const std::filesystem::path& path) {
  Handle d(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose);
  checkId(d.get(), (std::string("cannot open dataset ") + name + " in").c_str(), path);
  return readString(d.get(), false, path);
}

void writeArray(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* data,
                hsize_t rows, hsize_t cols, const char* units, const std::filesystem::path& path) {
  const hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(cols == 0 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle d(H5Dcreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Dclose);
  checkId(d.get(), (std::string("cannot create dataset ") + name + " in").c_str(), path);
  if (rows > 0)
    checkOk(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
            (std::string("cannot write dataset ") + name + " in").c_str(), path);
  if (units != nullptr) writeStringAttribute(d.get(), "units", units, path);
}

std::vector<hsize_t> datasetShape(hid_t dset, const std::filesystem::path& path) {
  Handle space(H5Dget_space(dset), H5Sclose);
  checkId(space.get(), "cannot read dataspace in", path);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("cannot read dataspace in", path);
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

}  // namespace mitralsph::h5
