// rths compresses a dataset's chunks itself, in parallel, and hands them to HDF5 ready-made
// (H5Dwrite_chunk): each stored chunk must inflate to the bytes HDF5's own filter pipeline
// deflates for the same dataset (checksum appended, shuffled), so that every reader (HDF5's
// checksum check, h5py, MATLAB) sees a normal file. (rths deflates with another zlib strategy
// than HDF5's, so the compressed bytes differ.)
#include <catch2/catch.hpp>
#include <hdf5.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "io/fletcher32.hpp"
#include "rths/io/hdf5_file.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

/// The dataset `name` written by HDF5 itself: the same type, chunks and filters as rths's
/// (Fletcher32, shuffle, deflate 1, in that order), from memory of type `mem_type`.
void write_with_hdf5(h5::Id file, const std::string& name, hid_t file_type, hid_t mem_type, const void* data,
                     std::vector<hsize_t> dims, std::vector<hsize_t> chunk) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  REQUIRE(H5Pset_chunk(props, static_cast<int>(chunk.size()), chunk.data()) >= 0);
  REQUIRE(H5Pset_fletcher32(props) >= 0);
  REQUIRE(H5Pset_shuffle(props) >= 0);
  REQUIRE(H5Pset_deflate(props, 1) >= 0);
  const hid_t set = H5Dcreate2(file, name.c_str(), file_type, space, H5P_DEFAULT, props, H5P_DEFAULT);
  REQUIRE(set >= 0);
  REQUIRE(H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
  H5Dclose(set);
  H5Pclose(props);
  H5Sclose(space);
}

/// A zlib stream inflated (the deflate filter's input).
std::vector<unsigned char> inflated(const std::vector<unsigned char>& stored) {
  z_stream z{};
  REQUIRE(inflateInit(&z) == Z_OK);
  std::vector<unsigned char> out(1 << 22);
  z.next_in = const_cast<unsigned char*>(stored.data());
  z.avail_in = static_cast<uInt>(stored.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  CHECK(inflate(&z, Z_FINISH) == Z_STREAM_END);
  out.resize(out.size() - z.avail_out);
  inflateEnd(&z);
  return out;
}

/// The size of `payload` deflated whole at level 1 with rths's strategy (Z_RLE).
std::size_t deflated_size(const std::vector<unsigned char>& payload) {
  z_stream z{};
  REQUIRE(deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_RLE) == Z_OK);
  std::vector<unsigned char> out(deflateBound(&z, static_cast<uLong>(payload.size())));
  z.next_in = const_cast<unsigned char*>(payload.data());
  z.avail_in = static_cast<uInt>(payload.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  CHECK(deflate(&z, Z_FINISH) == Z_STREAM_END);
  const std::size_t size = out.size() - z.avail_out;
  deflateEnd(&z);
  return size;
}

/// The bytes of every stored chunk of dataset `name`, in order.
std::vector<std::vector<unsigned char>> stored_chunks(h5::Id file, const std::string& name) {
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  REQUIRE(set >= 0);
  const hid_t space = H5Dget_space(set);
  hsize_t n = 0;
  REQUIRE(H5Dget_num_chunks(set, space, &n) >= 0);
  std::vector<std::vector<unsigned char>> out;
  for (hsize_t i = 0; i < n; ++i) {
    hsize_t offset[2] = {0, 0}, size = 0;
    unsigned mask = 0;
    haddr_t address = 0;
    REQUIRE(H5Dget_chunk_info(set, space, i, offset, &mask, &address, &size) >= 0);
    CHECK(mask == 0);  // every filter applied
    std::vector<unsigned char> bytes(size);
    std::uint32_t read_mask = 0;
    REQUIRE(H5Dread_chunk(set, H5P_DEFAULT, offset, &read_mask, bytes.data()) >= 0);
    out.push_back(std::move(bytes));
  }
  H5Sclose(space);
  H5Dclose(set);
  return out;
}

}  // namespace

TEST_CASE("datasets compressed in parallel store what HDF5's own filters store, and smaller than raw") {
  test::TempDir dir;
  const auto path = dir.path() / "chunks.h5";
  // Several chunks and a partial edge chunk each; values that compress somewhat, as signals do.
  std::vector<double> signal(3 * 16384 + 123);
  for (std::size_t i = 0; i < signal.size(); ++i) {
    signal[i] = std::sin(0.001 * static_cast<double>(i)) * 1e-3 + static_cast<double>(i % 7);
  }
  const std::size_t rows = 4096 + 77, cols = 3;
  std::vector<double> matrix(rows * cols);
  for (std::size_t i = 0; i < matrix.size(); ++i) matrix[i] = static_cast<double>(i) / 3.0;
  std::vector<std::int64_t> counts(20000);
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] = static_cast<std::int64_t>(i * i) - 5;
  std::vector<std::int8_t> status(17000);
  for (std::size_t i = 0; i < status.size(); ++i) status[i] = static_cast<std::int8_t>(i % 5);
  // A measured signal: its low mantissa bytes are noise, whose shuffled planes rths stores
  // instead of deflating them (the stream still inflates to HDF5's bytes).
  std::vector<double> measured(2 * 16384 + 9);
  std::uint64_t state = 0x2545f4914f6cdd1dull;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;  // a fixed sequence of bits
    measured[i] = 1e-3 * std::sin(0.002 * static_cast<double>(i)) + 1e-9 * static_cast<double>(state >> 11) * 0x1p-53;
  }
  std::vector<std::string> labels(16384 + 5);  // 3-byte strings: the checksum's 4 bytes are not whole elements
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = std::to_string(i % 1000);
  {
    h5::Handle f = h5::create_file(path);
    h5::write_vector(f.id(), "signal", signal, "m", "a signal");
    h5::write_vector(f.id(), "measured", measured, "m", "a signal with noise");
    h5::write_matrix(f.id(), "matrix", matrix, rows, cols, "-", "a matrix");
    h5::write_int64_vector(f.id(), "counts", counts, "counts");
    h5::write_int8_vector(f.id(), "status", status, "status");
    h5::write_string_vector(f.id(), "labels", labels, "labels");
    write_with_hdf5(f.id(), "signal_hdf5", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, signal.data(), {signal.size()}, {16384});
    write_with_hdf5(f.id(), "measured_hdf5", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, measured.data(), {measured.size()},
                    {16384});
    write_with_hdf5(f.id(), "matrix_hdf5", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, matrix.data(), {rows, cols}, {4096, cols});
    write_with_hdf5(f.id(), "counts_hdf5", H5T_STD_I64LE, H5T_NATIVE_INT64, counts.data(), {counts.size()}, {16384});
    write_with_hdf5(f.id(), "status_hdf5", H5T_STD_I8LE, H5T_NATIVE_INT8, status.data(), {status.size()}, {16384});
    std::string packed;
    for (const auto& l : labels) packed += l + std::string(3 - l.size(), '\0');
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 3);
    H5Tset_cset(type, H5T_CSET_UTF8);
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    write_with_hdf5(f.id(), "labels_hdf5", type, type, packed.data(), {labels.size()}, {16384});
    H5Tclose(type);
    h5::close_file(f, path);
  }
  const h5::Handle f = h5::open_file_read(path);
  for (const std::string name : {"signal", "measured", "matrix", "counts", "status", "labels"}) {
    INFO(name);
    const auto ours = stored_chunks(f.id(), name), theirs = stored_chunks(f.id(), name + "_hdf5");
    CHECK(ours.size() >= 2);
    REQUIRE(ours.size() == theirs.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
      const auto payload = inflated(ours[i]);
      CHECK(payload == inflated(theirs[i]));
      CHECK(ours[i].size() < payload.size());  // compressed
      // Storing the noise planes costs at most 1 % against deflating all of the chunk.
      CHECK(static_cast<double>(ours[i].size()) <= 1.01 * static_cast<double>(deflated_size(payload)) + 64.0);
    }
  }
  // And they read back (HDF5 verifies each chunk's checksum as it reads).
  CHECK(h5::read_vector(f.id(), "signal") == signal);
  CHECK(h5::read_vector(f.id(), "measured") == measured);
  std::size_t r = 0, c = 0;
  CHECK(h5::read_matrix(f.id(), "matrix", r, c) == matrix);
  CHECK(h5::read_int64_vector(f.id(), "counts") == counts);
  CHECK(h5::read_int8_vector(f.id(), "status") == status);
  CHECK(h5::read_string_vector(f.id(), "labels") == labels);
}

TEST_CASE("rths's Fletcher-32 is the checksum HDF5's own filter appends, for even and odd lengths") {
  // Chunks of 1-byte elements stored by HDF5 with the Fletcher-32 filter alone: each stored chunk
  // is its bytes and the 4-byte checksum (little-endian), which rths's own function must give.
  test::TempDir dir;
  const hid_t file = H5Fcreate((dir.path() / "f32.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(file >= 0);
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  int checked = 0;
  for (hsize_t n : {1u, 2u, 3u, 359u, 719u, 720u, 721u, 1441u, 4096u, 65537u}) {
    std::vector<unsigned char> data(n);
    for (auto& b : data) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      b = static_cast<unsigned char>(state >> 56);
    }
    if (n == 4096) std::fill(data.begin(), data.end(), 0xff);  // the largest words: the folds' carries
    const std::string name = "d" + std::to_string(n);
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    REQUIRE(H5Pset_chunk(props, 1, &n) >= 0);
    REQUIRE(H5Pset_fletcher32(props) >= 0);
    const hid_t set = H5Dcreate2(file, name.c_str(), H5T_STD_U8LE, space, H5P_DEFAULT, props, H5P_DEFAULT);
    REQUIRE(set >= 0);
    REQUIRE(H5Dwrite(set, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) >= 0);
    const hsize_t origin[1] = {0};
    hsize_t stored = 0;
    REQUIRE(H5Dget_chunk_storage_size(set, origin, &stored) >= 0);
    REQUIRE(stored == n + 4);
    std::vector<unsigned char> chunk(stored);
    std::uint32_t filters = 0;
    REQUIRE(H5Dread_chunk(set, H5P_DEFAULT, origin, &filters, chunk.data()) >= 0);
    CHECK(std::equal(data.begin(), data.end(), chunk.begin()));
    std::uint32_t hdf5_sum = 0;
    for (int i = 0; i < 4; ++i) hdf5_sum |= static_cast<std::uint32_t>(chunk[n + static_cast<hsize_t>(i)]) << (8 * i);
    INFO("bytes: " << n);
    CHECK(h5::fletcher32(data.data(), data.size()) == hdf5_sum);
    ++checked;
    H5Dclose(set);
    H5Pclose(props);
    H5Sclose(space);
  }
  H5Fclose(file);
  CHECK(checked == 10);
}
