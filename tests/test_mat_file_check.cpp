// The structural check that runs before matio reads a MATLAB file: files MATLAB and matio write
// pass it whatever they hold beside the record (structs, cells, text, empty arrays, compressed or
// not); corrupted sizes that would make matio allocate what a header claims are refused first.
#include <catch2/catch.hpp>
#include <matio.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "rths/error.hpp"
#include "rths/io/data_paths.hpp"
#include "rths/io/mat_file_check.hpp"
#include "rths/io/motion_files.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

using rths::test::put_u32;

std::uint32_t get_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

/// Writes `first` (a variable matio builds), then a 2×5 record named "motionAccel", with matio.
void write_with_matio(const std::filesystem::path& p, matvar_t* first, matio_compression compression) {
  mat_t* mat = Mat_CreateVer(p.string().c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(mat != nullptr);
  if (first != nullptr) {
    REQUIRE(Mat_VarWrite(mat, first, compression) == 0);
    Mat_VarFree(first);
  }
  double record[10] = {0.0, 0.1, 0.01, 0.2, 0.02, -0.3, 0.03, 0.1, 0.04, 0.0};  // column-major 2×5
  std::size_t dims[2] = {2, 5};
  matvar_t* motion = Mat_VarCreate("motionAccel", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, record, 0);
  REQUIRE(Mat_VarWrite(mat, motion, compression) == 0);
  Mat_VarFree(motion);
  Mat_Close(mat);
}

matvar_t* scalar(const char* name, double value) {
  std::size_t dims[2] = {1, 1};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &value, 0);  // copies the value
}

/// A 1×1 struct {gain = 2.5, note = 'abc', inner = {1×2 cell: 1.0, empty}}.
matvar_t* nested_struct() {
  std::size_t one[2] = {1, 1}, two[2] = {1, 2}, text_dims[2] = {1, 3}, empty[2] = {0, 0};
  const char* fields[] = {"gain", "note", "inner"};
  matvar_t* s = Mat_VarCreateStruct("settings", 2, one, fields, 3);
  Mat_VarSetStructFieldByName(s, "gain", 0, scalar("gain", 2.5));
  char text[] = "abc";
  Mat_VarSetStructFieldByName(s, "note", 0, Mat_VarCreate("note", MAT_C_CHAR, MAT_T_UINT8, 2, text_dims, text, 0));
  matvar_t* cell = Mat_VarCreate("inner", MAT_C_CELL, MAT_T_CELL, 2, two, nullptr, 0);
  Mat_VarSetCell(cell, 0, scalar("", 1.0));
  Mat_VarSetCell(cell, 1, Mat_VarCreate("", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, empty, nullptr, 0));
  Mat_VarSetStructFieldByName(s, "inner", 0, cell);
  return s;
}

/// A 1×2 cell {1.0, 2.0} named "c".
matvar_t* small_cell() {
  std::size_t two[2] = {1, 2};
  matvar_t* cell = Mat_VarCreate("c", MAT_C_CELL, MAT_T_CELL, 2, two, nullptr, 0);
  Mat_VarSetCell(cell, 0, scalar("", 1.0));
  Mat_VarSetCell(cell, 1, scalar("", 2.0));
  return cell;
}

}  // namespace

TEST_CASE("MATLAB files with structs, cells, text and empty arrays beside the record pass the check") {
  test::TempDir dir;
  for (const auto compression : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    INFO("compression " << compression);
    const auto p = dir.path() / "record.mat";
    write_with_matio(p, nested_struct(), compression);
    CHECK_NOTHROW(mat_file::check_mat_file(p));
    const auto cols = read_motion_mat(p);
    REQUIRE(cols.time_s.size() == 5);
    CHECK(cols.time_s[4] == 0.04);
    CHECK(cols.accel_mps2[2] == -0.3);  // m/s², as stored
    write_with_matio(p, small_cell(), compression);
    CHECK(read_motion_mat(p).time_s.size() == 5);
  }
  // The benchmark's own files, written by MATLAB: the cases (structs) and the records.
  for (const auto& e : std::filesystem::directory_iterator(data_directory() / "benchmark")) {
    if (e.path().extension() != ".mat") continue;
    INFO(e.path());
    CHECK_NOTHROW(mat_file::check_mat_file(e.path()));
  }
}

TEST_CASE("a .mat file whose sizes would make matio allocate what they claim is refused first") {
  test::TempDir dir;
  const auto p = dir.path() / "bad.mat";
  // Uncompressed, a matio file is the 128-byte header, then the first variable's miMATRIX tag
  // (type, bytes) at 128, its flags element at 136 and its dimensions element at 152 (data at
  // 160), then its name.
  write_with_matio(p, small_cell(), MAT_COMPRESSION_NONE);
  const std::string good = read_bytes(p);
  REQUIRE(get_u32(good, 128) == 14);
  REQUIRE(get_u32(good, 152) == 5);
  REQUIRE(get_u32(good, 164) == 2);

  auto refused = [&](const std::string& bytes, const char* expected) {
    write_bytes(p, bytes);
    CHECK_THROWS_WITH(mat_file::check_mat_file(p, "motion file"), Catch::Contains("motion file '" + p.string() + "'") &&
                                                                      Catch::Contains(expected));
    CHECK_THROWS_AS(read_motion_mat(p), InputError);
  };
  std::string bytes = good;
  put_u32(bytes, 164, 1'000'000);  // a 1×10^6 cell in a few hundred bytes
  refused(bytes, "more parts than its bytes can hold");
  bytes = good;
  put_u32(bytes, 132, 0);  // a top-level array of 0 bytes: matio would read the next one's tag as its flags
  refused(bytes, "an array's flags is missing");
  bytes = good;
  put_u32(bytes, 156, 0xfffffff0);  // dimensions claiming 4 GB (matio: a rank of 10^9)
  refused(bytes, "an array's dimensions claims");
  bytes = good;
  put_u32(bytes, 144, 16);  // the array class: a function handle
  refused(bytes, "function handle");
  bytes = good;
  bytes.resize(bytes.size() - 9);
  refused(bytes, "past the end of the file");

  // A record whose data element holds fewer values than its dimensions claim (matio would read
  // past it): header, tag, flags (136), dimensions (152), name "motionAccel" (168, 24 bytes),
  // then the data element at 192.
  write_with_matio(p, nullptr, MAT_COMPRESSION_NONE);
  bytes = read_bytes(p);
  REQUIRE(get_u32(bytes, 192) == 9);  // miDOUBLE
  REQUIRE(get_u32(bytes, 196) == 80);
  put_u32(bytes, 196, 72);
  refused(bytes, "holds 9 values where its dimensions say 10");

  // Every input the fuzzer found to exhaust memory through a header is refused by the check,
  // before matio (oom-148f… is well formed: it is the reader's case below).
  int ooms = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(RTHS_SOURCE_DIR) / "fuzz/regressions/motion_mat")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("oom-", 0) != 0 || name.rfind("oom-148f", 0) == 0) continue;
    INFO(e.path());
    CHECK_THROWS_AS(mat_file::check_mat_file(e.path()), InputError);
    ++ooms;
  }
  CHECK(ooms >= 4);
}

TEST_CASE("the reader reads the record it inspected, not the first variable of the same name") {
  // Two variables named motionAccel: an int32 2×5 first (not a record), then the real double
  // record. Reading by name would find the first; the reader takes the second's own values.
  // matio refuses to write a name twice: the file is spliced from two (header, then elements).
  test::TempDir dir;
  const auto p = dir.path() / "twins.mat";
  std::int32_t ints[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::size_t dims[2] = {2, 5};
  mat_t* mat = Mat_CreateVer((dir.path() / "ints.mat").string().c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(mat != nullptr);
  matvar_t* first = Mat_VarCreate("motionAccel", MAT_C_INT32, MAT_T_INT32, 2, dims, ints, 0);
  REQUIRE(Mat_VarWrite(mat, first, MAT_COMPRESSION_NONE) == 0);
  Mat_VarFree(first);
  Mat_Close(mat);
  write_with_matio(dir.path() / "record.mat", nullptr, MAT_COMPRESSION_NONE);
  write_bytes(p, read_bytes(dir.path() / "ints.mat") + read_bytes(dir.path() / "record.mat").substr(128));
  CHECK_NOTHROW(mat_file::check_mat_file(p));
  const auto cols = read_motion_mat(p);
  REQUIRE(cols.time_s.size() == 5);
  CHECK(cols.time_s[1] == 0.01);
  CHECK(cols.accel_mps2[2] == -0.3);
  // The fuzzer's case (a sparse twin whose read would have allocated 4 GB): refused or read, in bounds.
  const auto twin = std::filesystem::path(RTHS_SOURCE_DIR) / "fuzz/regressions/motion_mat/oom-148f106e36b6908c1eaec19e40fb9afa44d6fa61";
  try {
    CHECK(read_motion_mat(twin).time_s.size() == 5);
  } catch (const InputError&) {
    SUCCEED("refused");
  }
}

TEST_CASE("a .mat motion file names the 2-column matrices it passed over, and a text header is no data") {
  test::TempDir dir;
  // Another 2×3 record before motionAccel: the one named ...Accel is read, the other noted.
  double other[6] = {0.0, 1.0, 0.1, 2.0, 0.2, 3.0};
  std::size_t dims[2] = {2, 3};
  const auto two = dir.path() / "two.mat";
  write_with_matio(two, Mat_VarCreate("calibration", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, other, 0), MAT_COMPRESSION_NONE);
  const auto cols = read_motion_mat(two);
  REQUIRE(cols.time_s.size() == 5);
  REQUIRE(cols.notes.size() == 1);
  CHECK_THAT(cols.notes[0], Catch::Contains("read variable 'motionAccel' (its name ends in Accel)") &&
                                Catch::Contains("passed over the other 2-column matrices 'calibration'"));
  // A char "header" beside the record is not a matrix of numbers: nothing to note, nothing lost.
  const char text[] = "time,accel";
  std::size_t text_dims[2] = {1, sizeof(text) - 1};
  const auto header = dir.path() / "header.mat";
  write_with_matio(header, Mat_VarCreate("header", MAT_C_CHAR, MAT_T_UINT8, 2, text_dims, const_cast<char*>(text), 0),
                   MAT_COMPRESSION_NONE);
  const auto with_header = read_motion_mat(header);
  CHECK(with_header.time_s.size() == 5);
  CHECK(with_header.notes.empty());
  // One record alone: no note.
  write_with_matio(dir.path() / "one.mat", nullptr, MAT_COMPRESSION_NONE);
  CHECK(read_motion_mat(dir.path() / "one.mat").notes.empty());
}

TEST_CASE("cells nested deeper than the limit and arrays of more than 64 dimensions are refused") {
  test::TempDir dir;
  const auto p = dir.path() / "deep.mat";
  std::size_t one[2] = {1, 1};
  matvar_t* inner = scalar("", 1.0);
  for (int depth = 0; depth < mat_file::kMaxDepth + 2; ++depth) {
    matvar_t* cell = Mat_VarCreate(depth == mat_file::kMaxDepth + 1 ? "deep" : "", MAT_C_CELL, MAT_T_CELL, 2, one, nullptr, 0);
    Mat_VarSetCell(cell, 0, inner);
    inner = cell;
  }
  write_with_matio(p, inner, MAT_COMPRESSION_NONE);
  CHECK_THROWS_WITH(mat_file::check_mat_file(p), Catch::Contains("nested more than 32 deep"));

  std::vector<std::size_t> dims(80, 1);
  double value = 1.0;
  write_with_matio(p, Mat_VarCreate("wide", MAT_C_DOUBLE, MAT_T_DOUBLE, 80, dims.data(), &value, 0), MAT_COMPRESSION_NONE);
  CHECK_THROWS_WITH(mat_file::check_mat_file(p), Catch::Contains("2 to 64 miINT32 values"));
  dims.resize(64);
  write_with_matio(p, Mat_VarCreate("wide", MAT_C_DOUBLE, MAT_T_DOUBLE, 64, dims.data(), &value, 0), MAT_COMPRESSION_NONE);
  CHECK_NOTHROW(mat_file::check_mat_file(p));
}
