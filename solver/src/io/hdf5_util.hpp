#pragma once
// Private helpers over the HDF5 C API for io/: owned handles, errors as exceptions carrying
// HDF5's own message, and the few attribute/dataset shapes the result and checkpoint files use.
// Callers hold an Hdf5Lock around every use.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace mitralsph::h5 {

// An hid_t with its close function; closed when it goes out of scope.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  // Closes now and reports whether HDF5 accepted the close (a flush can fail here).
  bool reset() {
    bool ok = true;
    if (id_ >= 0 && close_ != nullptr) ok = close_(id_) >= 0;
    id_ = -1;
    return ok;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// The calling thread's HDF5 error stack as one line, most specific entry first; clears it.
std::string errorMessage();
// Throws std::runtime_error("<what> '<path>': <HDF5's message>").
[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path);

inline hid_t checkId(hid_t id, const char* what, const std::filesystem::path& path) {
  if (id < 0) fail(what, path);
  return id;
}
inline void checkOk(herr_t status, const char* what, const std::filesystem::path& path) {
  if (status < 0) fail(what, path);
}

// File access: the 1.8 object format (checksummed metadata, no "open for writing" flag in the
// superblock that would make a killed writer's file unopenable without h5clear), and no flock,
// so that a reader in another process is not refused while a run writes; see api/hdf5-layout.md.
Handle fileAccess();
Handle createFile(const std::filesystem::path& path);
Handle openFile(const std::filesystem::path& path, bool write);
// fsync of the file's descriptor after H5Fflush, so the commit order also holds across a
// host crash, not only a killed process.
void syncFile(hid_t file, const std::filesystem::path& path);

Handle openGroup(hid_t loc, const std::string& name, const std::filesystem::path& path);
Handle createGroup(hid_t loc, const std::string& name, const std::filesystem::path& path);
bool exists(hid_t loc, const std::string& name);

template <class T>
hid_t nativeType() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
}
template <class T>
hid_t fileType() {
  if constexpr (std::is_same_v<T, double>) return H5T_IEEE_F64LE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_STD_I32LE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_STD_I64LE;
}

bool hasAttribute(hid_t obj, const char* name);
void writeStringAttribute(hid_t obj, const char* name, const std::string& value,
                          const std::filesystem::path& path);
std::string readStringAttribute(hid_t obj, const char* name, const std::filesystem::path& path);
// Creates the attribute, or overwrites it in place when it exists (same size: no header churn).
void writeScalarAttribute(hid_t obj, const char* name, hid_t mem_type, hid_t file_type,
                          const void* value, const std::filesystem::path& path);
void readScalarAttribute(hid_t obj, const char* name, hid_t mem_type, void* value,
                         const std::filesystem::path& path);

template <class T>
void writeScalar(hid_t obj, const char* name, T value, const std::filesystem::path& path) {
  writeScalarAttribute(obj, name, nativeType<T>(), fileType<T>(), &value, path);
}
template <class T>
T readScalar(hid_t obj, const char* name, const std::filesystem::path& path) {
  T value{};
  readScalarAttribute(obj, name, nativeType<T>(), &value, path);
  return value;
}

void writeStringDataset(hid_t loc, const char* name, const std::string& value,
                        const std::filesystem::path& path);
std::string readStringDataset(hid_t loc, const char* name, const std::filesystem::path& path);

// A contiguous dataset of rows x cols (cols == 0: rank 1 of `rows`), with a `units` attribute
// unless units is null.
void writeArray(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* data,
                hsize_t rows, hsize_t cols, const char* units, const std::filesystem::path& path);
template <class T>
void writeArray(hid_t loc, const char* name, std::span<const T> data, hsize_t cols,
                const char* units, const std::filesystem::path& path) {
  const hsize_t rows = cols == 0 ? data.size() : data.size() / cols;
  writeArray(loc, name, nativeType<T>(), fileType<T>(), data.data(), rows, cols, units, path);
}
// Dimensions of a dataset (empty for a scalar).
std::vector<hsize_t> datasetShape(hid_t dset, const std::filesystem::path& path);
template <class T>
std::vector<T> readArray(hid_t loc, const char* name, const std::filesystem::path& path,
                         std::vector<hsize_t>* shape = nullptr) {
  Handle d(checkId(H5Dopen2(loc, name, H5P_DEFAULT), "cannot open dataset", path), H5Dclose);
  const auto dims = datasetShape(d.get(), path);
  hsize_t n = 1;
  for (hsize_t k : dims) n *= k;
  std::vector<T> out(n);
  if (n > 0)
    checkOk(H5Dread(d.get(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
            "cannot read dataset", path);
  if (shape != nullptr) *shape = dims;
  return out;
}

}  // namespace mitralsph::h5
