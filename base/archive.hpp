#pragma once
/// @file archive.hpp
/// @brief Named arrays in one HDF5 file: what a checkpoint is made of.
///
/// A checkpoint is a tree of datasets named by paths ("dem/particles/x"), each a one-dimensional
/// array of one element type (double, signed or unsigned integers of 8 to 64 bits, or a string).
/// Every library writes its own state under its own prefix and reads it back by the same names;
/// none sees HDF5 (the file format is this file's business alone). Vec3 arrays are stored as
/// n x 3 doubles, bit for bit.
///
/// Writing goes to an HDF5 file in memory that commit() writes to `path.tmp` in one piece and
/// renames onto `path`: a crash or a full disk while writing keeps the previous file whole, and
/// leaves nothing open in HDF5. A writer that is not `active` (an MPI rank that does not write)
/// accepts and drops everything, so that collective code calls it the same way on every rank. The
/// bulk of a decomposed run, one part per rank (put_parts), is written by every rank at once into
/// the same file through parallel HDF5 (MPI-IO), not sent to the writing rank.
///
/// Reading checks what it reads: a file that is not HDF5, a missing name, or a dataset of another
/// element type throws InputError naming the file and the dataset (a truncated or foreign file
/// is refused, not misread).

#include "base/vec3.hpp"

#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace pulvis {

class ArchiveWriter {
public:
  /// Creates `path`.tmp (replacing an old one) when `active`; throws RunError if it cannot.
  explicit ArchiveWriter(std::filesystem::path path, bool active = true);
  ~ArchiveWriter(); ///< without commit(): closes and removes the temporary file
  ArchiveWriter(const ArchiveWriter&)            = delete;
  ArchiveWriter& operator=(const ArchiveWriter&) = delete;
  ArchiveWriter(ArchiveWriter&& other) noexcept
      : path_(std::move(other.path_)), tmp_(std::move(other.tmp_)), file_(other.file_),
        comm_(other.comm_), writer_rank_(other.writer_rank_), part_(std::move(other.part_)),
        part_names_(std::move(other.part_names_)) {
    other.file_ = -1;
    other.comm_ = MPI_COMM_NULL;
  }

  void put(const std::string& name, std::span<const double> data);
  void put(const std::string& name, std::span<const std::int64_t> data);
  void put(const std::string& name, std::span<const std::uint64_t> data);
  void put(const std::string& name, std::span<const std::uint32_t> data);
  void put(const std::string& name, std::span<const std::uint16_t> data);
  void put(const std::string& name, std::span<const std::uint8_t> data);
  void put(const std::string& name, std::span<const Vec3> data);
  /// Scalars, as arrays of one element.
  void put(const std::string& name, double value) { put(name, std::span<const double>(&value, 1)); }
  void put_int(const std::string& name, std::int64_t value) {
    put(name, std::span<const std::int64_t>(&value, 1));
  }
  void put(const std::string& name, const std::string& text);
  /// Sequences of strings, as one string per element under name/0, name/1, ... plus name/size.
  void put(const std::string& name, const std::vector<std::string>& texts);

  /// Collective over `comm`, of which exactly one rank holds the active writer: each rank's
  /// `part` under prefix/rank_<r> (r its rank in comm), as uint8. The writing rank makes the
  /// datasets now; every rank writes its own part in commit(), which is then collective too.
  void put_parts(const std::string& prefix, MPI_Comm comm, std::vector<std::uint8_t> part);

  [[nodiscard]] bool active() const { return file_ >= 0; }
  /// An archive in memory (no file): for the part of a checkpoint one MPI rank holds, which
  /// image() turns into bytes that another archive stores (ArchiveReader(image, name) reads it).
  [[nodiscard]] static ArchiveWriter in_memory();
  /// The bytes of an in-memory archive, as an HDF5 file image.
  [[nodiscard]] std::vector<std::uint8_t> image() const;
  /// Closes the file and renames it onto the final path (no-op when inactive); throws RunError
  /// naming the file if it cannot. After put_parts: collective, every rank's part written first
  /// (an error on any rank is every rank's).
  void commit();

private:
  ArchiveWriter() = default;
  void write(const std::string& name, int kind, const void* data, std::size_t n);
  /// commit()'s first part: the file made in memory written to `path`.tmp in one piece (closing
  /// the in-memory file whatever happens); false if that failed (a full disk).
  bool store_image();
  /// commit()'s parallel part: every rank writes part_ into the closed file; 1 on success.
  int write_parts();

  std::filesystem::path     path_, tmp_;
  std::int64_t              file_        = -1;            // hid_t
  MPI_Comm                  comm_        = MPI_COMM_NULL; // of put_parts
  int                       writer_rank_ = 0;
  std::vector<std::uint8_t> part_;       // this rank's part, written in commit()
  std::vector<std::string>  part_names_; // every rank's dataset
};

class ArchiveReader {
public:
  /// Opens `path`; throws InputError naming it if it is missing or not an HDF5 file.
  explicit ArchiveReader(std::filesystem::path path);
  /// Reads an image made by ArchiveWriter::image(); `name` stands for the file in messages.
  ArchiveReader(std::span<const std::uint8_t> image, std::filesystem::path name);
  ~ArchiveReader();
  ArchiveReader(const ArchiveReader&)            = delete;
  ArchiveReader& operator=(const ArchiveReader&) = delete;

  [[nodiscard]] bool has(const std::string& name) const;

  [[nodiscard]] std::vector<double>        doubles(const std::string& name) const;
  [[nodiscard]] std::vector<std::int64_t>  int64s(const std::string& name) const;
  [[nodiscard]] std::vector<std::uint64_t> uint64s(const std::string& name) const;
  [[nodiscard]] std::vector<std::uint32_t> uint32s(const std::string& name) const;
  [[nodiscard]] std::vector<std::uint16_t> uint16s(const std::string& name) const;
  [[nodiscard]] std::vector<std::uint8_t>  uint8s(const std::string& name) const;
  [[nodiscard]] std::vector<Vec3>          vec3s(const std::string& name) const;
  /// A scalar: an array of exactly one element.
  [[nodiscard]] double                   scalar(const std::string& name) const;
  [[nodiscard]] std::int64_t             integer(const std::string& name) const;
  [[nodiscard]] std::string              text(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> texts(const std::string& name) const;
  /// An array that must have `n` elements (the reader names the dataset and both sizes).
  [[nodiscard]] std::vector<double> doubles(const std::string& name, std::size_t n) const;

  /// The array of element type T (one of the above) under `name`, into `out`.
  template <class T> void get(const std::string& name, std::vector<T>& out) const {
    if constexpr (std::is_same_v<T, double>)
      out = doubles(name);
    else if constexpr (std::is_same_v<T, std::int64_t>)
      out = int64s(name);
    else if constexpr (std::is_same_v<T, std::uint64_t>)
      out = uint64s(name);
    else if constexpr (std::is_same_v<T, std::uint32_t>)
      out = uint32s(name);
    else if constexpr (std::is_same_v<T, std::uint16_t>)
      out = uint16s(name);
    else if constexpr (std::is_same_v<T, std::uint8_t>)
      out = uint8s(name);
    else {
      static_assert(std::is_same_v<T, Vec3>, "no such element type in an archive");
      out = vec3s(name);
    }
  }
  /// Throws InputError naming the file and `what` unless `ok`: for the consistency checks of
  /// what was read (sizes that must agree, indices in range).
  void require(bool ok, const std::string& what) const;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

private:
  /// Reads name's elements into `out` (resized) after checking the stored type is `type`.
  void read(const std::string& name, int kind, std::vector<unsigned char>& out,
            std::size_t& n) const;
  template <class T> std::vector<T> typed(const std::string& name, int kind) const;

  std::filesystem::path path_;
  std::int64_t          file_ = -1;
};

} // namespace pulvis
