#include "base/archive.hpp"

#include "base/error.hpp"

#include <atomic>
#include <hdf5.h>

#include <cstring>
#include <fstream>

namespace pulvis {

namespace {

// Element kinds and their HDF5 types: the file stores little-endian IEEE doubles and integers
// whatever the machine, and a read checks the stored class, size and sign.
enum Kind { kDouble, kInt64, kUInt64, kUInt32, kUInt16, kUInt8 };

/// A kind's type in the file and in memory, its size and its name (for messages).
struct KindInfo {
  hid_t       file, memory;
  std::size_t size;
  const char* name;
};
// The H5T_* names are run-time values (HDF5 opens its library on first use): looked up per call.
KindInfo info(int kind) {
  switch (kind) {
  case kDouble:
    return {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, "double"};
  case kInt64:
    return {H5T_STD_I64LE, H5T_NATIVE_INT64, 8, "int64"};
  case kUInt64:
    return {H5T_STD_U64LE, H5T_NATIVE_UINT64, 8, "uint64"};
  case kUInt32:
    return {H5T_STD_U32LE, H5T_NATIVE_UINT32, 4, "uint32"};
  case kUInt16:
    return {H5T_STD_U16LE, H5T_NATIVE_UINT16, 2, "uint16"};
  default:
    return {H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, "uint8"};
  }
}

/// Silences HDF5's own error printing for the life of the object: every failure is reported by
/// the caller, with the file's and the dataset's names.
class QuietErrors {
public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&)            = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void*       data_ = nullptr;
};

/// Closes an HDF5 handle at the end of a scope.
struct Handle {
  Handle(hid_t handle, herr_t (*closer)(hid_t)) : id(handle), close(closer) {}
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0)
      close(id);
  }
  Handle(const Handle&)            = delete;
  Handle& operator=(const Handle&) = delete;
};

/// A name of its own for each archive in memory: HDF5 takes a second open of a name for the
/// first file, even for the core driver.
std::string memory_name() {
  static std::atomic<long> next{0};
  return fmt::format("pulvis-memory-archive-{}", next++);
}

} // namespace

ArchiveWriter::ArchiveWriter(std::filesystem::path path, bool active)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
  if (!active)
    return;
  // The file is made in memory (HDF5's core driver, no backing store) and written to disk in one
  // piece by commit(): a full disk is then a failed stream write, after which HDF5 holds nothing
  // open. A file HDF5 could not close (its last flush failing on a full disk) stayed open inside
  // the library, which crashed closing it again at MPI's finalisation (exit 139).
  QuietErrors quiet;
  {
    std::ofstream probe(tmp_, std::ios::binary | std::ios::trunc);
    if (!probe)
      throw RunError(fmt::format("{}: cannot create the checkpoint file", tmp_.string()));
  }
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_fapl_core(fapl.id, 1 << 20, 0);
  file_ = H5Fcreate(memory_name().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
  if (file_ < 0)
    throw RunError(fmt::format("{}: cannot create the checkpoint file", tmp_.string()));
}

bool ArchiveWriter::store_image() {
  const bool        flushed = H5Fflush(hid_t(file_), H5F_SCOPE_GLOBAL) >= 0;
  const ssize_t     length  = flushed ? H5Fget_file_image(hid_t(file_), nullptr, 0) : -1;
  std::vector<char> bytes(length > 0 ? std::size_t(length) : 0);
  const bool        imaged =
      length > 0 && H5Fget_file_image(hid_t(file_), bytes.data(), bytes.size()) == length;
  H5Fclose(hid_t(file_)); // in memory: nothing to write, nothing left open
  file_ = -1;
  if (!imaged)
    return false;
  std::ofstream out(tmp_, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.flush();
  return bool(out);
}

ArchiveWriter::~ArchiveWriter() {
  if (file_ < 0)
    return;
  H5Fclose(hid_t(file_));
  if (tmp_.empty()) // in memory
    return;
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

ArchiveWriter ArchiveWriter::in_memory() {
  ArchiveWriter w;
  Handle        fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_fapl_core(fapl.id, 1 << 20, 0); // grows by 1 MiB, never written to disk
  w.path_ = "(memory)";
  w.file_ = H5Fcreate(memory_name().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
  if (w.file_ < 0)
    throw RunError("cannot create an archive in memory");
  return w;
}

std::vector<std::uint8_t> ArchiveWriter::image() const {
  PULVIS_CHECK(file_ >= 0 && tmp_.empty(), "image() of an archive that is not in memory");
  H5Fflush(hid_t(file_), H5F_SCOPE_GLOBAL);
  const ssize_t length = H5Fget_file_image(hid_t(file_), nullptr, 0);
  PULVIS_CHECK(length > 0, "cannot take the image of an archive in memory");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(length));
  H5Fget_file_image(hid_t(file_), bytes.data(), bytes.size());
  return bytes;
}

void ArchiveWriter::write(const std::string& name, int kind, const void* data, std::size_t n) {
  if (file_ < 0)
    return;
  QuietErrors   quiet;
  Handle        lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  const hsize_t dims[1] = {hsize_t(n)};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle space{H5Screate_simple(1, dims, nullptr), H5Sclose};
  Handle set{H5Dcreate2(hid_t(file_), name.c_str(), info(kind).file, space.id, lcpl.id, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose};
  if (set.id < 0 ||
      (n > 0 && H5Dwrite(set.id, info(kind).memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
    throw RunError(
        fmt::format("{}: cannot write '{}' ({} elements; disk full?)", tmp_.string(), name, n));
}

void ArchiveWriter::put(const std::string& name, std::span<const double> d) {
  write(name, kDouble, d.data(), d.size());
}
void ArchiveWriter::put(const std::string& name, std::span<const std::int64_t> d) {
  write(name, kInt64, d.data(), d.size());
}
void ArchiveWriter::put(const std::string& name, std::span<const std::uint64_t> d) {
  write(name, kUInt64, d.data(), d.size());
}
void ArchiveWriter::put(const std::string& name, std::span<const std::uint32_t> d) {
  write(name, kUInt32, d.data(), d.size());
}
void ArchiveWriter::put(const std::string& name, std::span<const std::uint16_t> d) {
  write(name, kUInt16, d.data(), d.size());
}
void ArchiveWriter::put(const std::string& name, std::span<const std::uint8_t> d) {
  write(name, kUInt8, d.data(), d.size());
}
void ArchiveWriter::put(const std::string& name, std::span<const Vec3> d) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
  write(name, kDouble, d.data(), 3 * d.size());
}
void ArchiveWriter::put(const std::string& name, const std::string& text) {
  write(name, kUInt8, text.data(), text.size());
}
void ArchiveWriter::put(const std::string& name, const std::vector<std::string>& texts) {
  put_int(name + "/size", std::int64_t(texts.size()));
  for (std::size_t k = 0; k < texts.size(); ++k)
    put(fmt::format("{}/{}", name, k), texts[k]);
}

void ArchiveWriter::put_parts(const std::string& prefix, MPI_Comm comm,
                              std::vector<std::uint8_t> part) {
  PULVIS_CHECK(comm_ == MPI_COMM_NULL, "put_parts() twice on one archive");
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const std::uint64_t        mine = part.size();
  std::vector<std::uint64_t> sizes(static_cast<std::size_t>(size));
  MPI_Allgather(&mine, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, comm);
  int writers = active() ? 1 : 0, writer = active() ? rank : size;
  MPI_Allreduce(MPI_IN_PLACE, &writers, 1, MPI_INT, MPI_SUM, comm);
  MPI_Allreduce(MPI_IN_PLACE, &writer, 1, MPI_INT, MPI_MIN, comm);
  PULVIS_CHECK(writers == 1, "put_parts() needs exactly one writing rank, not {}", writers);
  for (int r = 0; r < size; ++r)
    part_names_.push_back(fmt::format("{}/rank_{}", prefix, r));
  comm_        = comm;
  writer_rank_ = writer;
  part_        = std::move(part);
  if (!active())
    return;
  // Contiguous and allocated now, without fill: the ranks' writes later only fill their bytes.
  QuietErrors quiet;
  Handle      lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  H5Pset_layout(dcpl.id, H5D_CONTIGUOUS);
  H5Pset_alloc_time(dcpl.id, H5D_ALLOC_TIME_EARLY);
  H5Pset_fill_time(dcpl.id, H5D_FILL_TIME_NEVER);
  for (int r = 0; r < size; ++r) {
    const hsize_t dims[1] = {hsize_t(sizes[std::size_t(r)])};
    Handle        space{H5Screate_simple(1, dims, nullptr), H5Sclose};
    Handle set{H5Dcreate2(hid_t(file_), part_names_[std::size_t(r)].c_str(), info(kUInt8).file,
                          space.id, lcpl.id, dcpl.id, H5P_DEFAULT),
               H5Dclose};
    if (set.id < 0)
      throw RunError(fmt::format("{}: cannot make '{}' ({} bytes; disk full?)", tmp_.string(),
                                 part_names_[std::size_t(r)], dims[0]));
  }
}

int ArchiveWriter::write_parts() {
  QuietErrors quiet;
  int         rank = 0;
  MPI_Comm_rank(comm_, &rank);
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_fapl_mpio(fapl.id, comm_, MPI_INFO_NULL);
  // Opening, and closing, the file and its datasets are collective; each rank then writes its
  // own dataset alone (independent transfer).
  Handle file{H5Fopen(tmp_.c_str(), H5F_ACC_RDWR, fapl.id), H5Fclose};
  if (file.id < 0)
    return 0;
  int ok = 1;
  for (std::size_t r = 0; r < part_names_.size(); ++r) {
    Handle set{H5Dopen2(file.id, part_names_[r].c_str(), H5P_DEFAULT), H5Dclose};
    if (set.id < 0)
      ok = 0;
    else if (int(r) == rank && !part_.empty() &&
             H5Dwrite(set.id, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, part_.data()) < 0)
      ok = 0;
  }
  return ok;
}

void ArchiveWriter::commit() {
  if (comm_ == MPI_COMM_NULL && file_ < 0)
    return;
  int closed = 1;
  if (file_ >= 0)
    closed = store_image() ? 1 : 0;
  if (comm_ != MPI_COMM_NULL) {
    // The writer's file is whole but for the parts: every rank writes its own, then the
    // writer renames it. Every rank learns each outcome (no rank waits for one that threw).
    MPI_Bcast(&closed, 1, MPI_INT, writer_rank_, comm_);
    int written = closed ? write_parts() : 0;
    MPI_Allreduce(MPI_IN_PLACE, &written, 1, MPI_INT, MPI_MIN, comm_);
    int rank = 0;
    MPI_Comm_rank(comm_, &rank);
    int renamed = 0;
    if (rank == writer_rank_) {
      std::error_code ec;
      if (closed && written)
        std::filesystem::rename(tmp_, path_, ec);
      renamed = closed && written && !ec;
      if (!renamed)
        std::filesystem::remove(tmp_, ec);
    }
    MPI_Bcast(&renamed, 1, MPI_INT, writer_rank_, comm_);
    comm_ = MPI_COMM_NULL;
    if (!renamed)
      throw RunError(fmt::format("{}: cannot write the checkpoint file{}", path_.string(),
                                 !closed    ? " (disk full?)"
                                 : !written ? " (the ranks' parts through MPI-IO)"
                                            : ": cannot rename it"));
    return;
  }
  std::error_code ec;
  if (closed)
    std::filesystem::rename(tmp_, path_, ec);
  if (!closed || ec) {
    std::filesystem::remove(tmp_, ec);
    throw RunError(fmt::format("{}: cannot write the checkpoint file{}", path_.string(),
                               !closed ? " (disk full?)" : ": " + ec.message()));
  }
}

ArchiveReader::ArchiveReader(std::filesystem::path path) : path_(std::move(path)) {
  QuietErrors quiet;
  if (!std::filesystem::is_regular_file(path_))
    throw InputError(fmt::format("{}: no such checkpoint file", path_.string()));
  if (H5Fis_hdf5(path_.c_str()) <= 0)
    throw InputError(fmt::format("{}: not a Pulvis checkpoint (not an HDF5 file)", path_.string()));
  file_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0)
    throw InputError(
        fmt::format("{}: cannot open the checkpoint file (truncated?)", path_.string()));
}

ArchiveReader::ArchiveReader(std::span<const std::uint8_t> image, std::filesystem::path name)
    : path_(std::move(name)) {
  QuietErrors quiet;
  Handle      fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_fapl_core(fapl.id, 1 << 20, 0);
  // The library copies the image (no callbacks): the span need not outlive the reader.
  if (image.empty() ||
      H5Pset_file_image(fapl.id, const_cast<std::uint8_t*>(image.data()), image.size()) < 0)
    throw InputError(fmt::format("{}: an empty or unreadable part", path_.string()));
  file_ = H5Fopen(memory_name().c_str(), H5F_ACC_RDONLY, fapl.id);
  if (file_ < 0)
    throw InputError(fmt::format("{}: cannot read the part (truncated?)", path_.string()));
}

ArchiveReader::~ArchiveReader() {
  if (file_ >= 0)
    H5Fclose(hid_t(file_));
}

bool ArchiveReader::has(const std::string& name) const {
  QuietErrors quiet;
  // Each link on the path must exist for H5Lexists to answer about the last one.
  std::size_t at = 0;
  for (;;) {
    at                     = name.find('/', at + 1);
    const std::string part = name.substr(0, at);
    if (H5Lexists(hid_t(file_), part.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (at == std::string::npos)
      return true;
  }
}

void ArchiveReader::read(const std::string& name, int kind, std::vector<unsigned char>& out,
                         std::size_t& n) const {
  if (!has(name))
    throw InputError(fmt::format("{}: the checkpoint has no '{}' (truncated, or written by "
                                 "another version?)",
                                 path_.string(), name));
  QuietErrors quiet;
  Handle      set{H5Dopen2(hid_t(file_), name.c_str(), H5P_DEFAULT), H5Dclose};
  Handle      type{set.id >= 0 ? H5Dget_type(set.id) : -1, H5Tclose};
  Handle      space{set.id >= 0 ? H5Dget_space(set.id) : -1, H5Sclose};
  if (set.id < 0 || type.id < 0 || space.id < 0 || H5Sget_simple_extent_ndims(space.id) != 1)
    throw InputError(fmt::format("{}: '{}' is not a one-dimensional array", path_.string(), name));
  const bool floating = H5Tget_class(type.id) == H5T_FLOAT;
  const bool match    = H5Tget_size(type.id) == info(kind).size && floating == (kind == kDouble) &&
                     (floating || (H5Tget_sign(type.id) == H5T_SGN_2) == (kind == kInt64));
  if (!match)
    throw InputError(
        fmt::format("{}: '{}' is not an array of {}", path_.string(), name, info(kind).name));
  hsize_t dims[1] = {0};
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  n = std::size_t(dims[0]);
  out.resize(n * info(kind).size);
  if (n > 0 && H5Dread(set.id, info(kind).memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw InputError(fmt::format("{}: cannot read '{}' (truncated file?)", path_.string(), name));
}

template <class T> std::vector<T> ArchiveReader::typed(const std::string& name, int kind) const {
  std::vector<unsigned char> bytes;
  std::size_t                n = 0;
  read(name, kind, bytes, n);
  std::vector<T> out(n);
  if (n > 0)
    std::memcpy(out.data(), bytes.data(), n * sizeof(T));
  return out;
}

std::vector<double> ArchiveReader::doubles(const std::string& name) const {
  return typed<double>(name, kDouble);
}
std::vector<std::int64_t> ArchiveReader::int64s(const std::string& name) const {
  return typed<std::int64_t>(name, kInt64);
}
std::vector<std::uint64_t> ArchiveReader::uint64s(const std::string& name) const {
  return typed<std::uint64_t>(name, kUInt64);
}
std::vector<std::uint32_t> ArchiveReader::uint32s(const std::string& name) const {
  return typed<std::uint32_t>(name, kUInt32);
}
std::vector<std::uint16_t> ArchiveReader::uint16s(const std::string& name) const {
  return typed<std::uint16_t>(name, kUInt16);
}
std::vector<std::uint8_t> ArchiveReader::uint8s(const std::string& name) const {
  return typed<std::uint8_t>(name, kUInt8);
}
std::vector<Vec3> ArchiveReader::vec3s(const std::string& name) const {
  const auto d = doubles(name);
  if (d.size() % 3 != 0)
    throw InputError(fmt::format("{}: '{}' has {} values, not a whole number of 3-vectors",
                                 path_.string(), name, d.size()));
  std::vector<Vec3> out(d.size() / 3);
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = {d[3 * k], d[3 * k + 1], d[3 * k + 2]};
  return out;
}
std::vector<double> ArchiveReader::doubles(const std::string& name, std::size_t n) const {
  auto d = doubles(name);
  if (d.size() != n)
    throw InputError(fmt::format("{}: '{}' has {} values, expected {} (written for another "
                                 "scene?)",
                                 path_.string(), name, d.size(), n));
  return d;
}
void ArchiveReader::require(bool ok, const std::string& what) const {
  if (!ok)
    throw InputError(fmt::format("{}: {} (a damaged checkpoint, or one of another scene)",
                                 path_.string(), what));
}

double ArchiveReader::scalar(const std::string& name) const {
  return doubles(name, 1)[0];
}
std::int64_t ArchiveReader::integer(const std::string& name) const {
  const auto v = int64s(name);
  if (v.size() != 1)
    throw InputError(fmt::format("{}: '{}' is not a single integer", path_.string(), name));
  return v[0];
}
std::string ArchiveReader::text(const std::string& name) const {
  const auto bytes = uint8s(name);
  return {bytes.begin(), bytes.end()};
}
std::vector<std::string> ArchiveReader::texts(const std::string& name) const {
  const auto n = integer(name + "/size");
  if (n < 0)
    throw InputError(fmt::format("{}: '{}' has a negative size", path_.string(), name));
  std::vector<std::string> out;
  for (std::int64_t k = 0; k < n; ++k)
    out.push_back(text(fmt::format("{}/{}", name, k)));
  return out;
}

} // namespace pulvis
