#include "rths/io/mat_file_check.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "rths/error.hpp"

namespace rths::mat_file {
namespace {

// Data types and array classes of the MAT-file format (chapter 1, tables 1-1 and 1-3).
constexpr std::uint32_t kInt8 = 1, kInt32 = 5, kUInt32 = 6, kMatrix = 14, kCompressed = 15;
constexpr std::uint32_t kCellClass = 1, kStructClass = 2, kObjectClass = 3, kCharClass = 4,
                        kSparseClass = 5, kUInt64Class = 15, kFunctionClass = 16, kOpaqueClass = 17;

/// Bytes of one value of a numeric data type (miINT8 … miUINT64), 0 for the others.
std::size_t value_bytes(std::uint32_t type) {
  switch (type) {
    case 1: case 2: return 1;          // miINT8, miUINT8
    case 3: case 4: return 2;          // miINT16, miUINT16
    case 5: case 6: case 7: return 4;  // miINT32, miUINT32, miSINGLE
    case 9: case 12: case 13: return 8;  // miDOUBLE, miINT64, miUINT64
    default: return 0;
  }
}

std::string fmt_count(double v) { return std::to_string(static_cast<unsigned long long>(v)); }

/// One data element: its type, its data bytes [data, data + size) and where the next one starts.
struct Element {
  std::uint32_t type = 0;
  std::size_t size = 0;  // bytes of data
  std::size_t data = 0;  // offset of the data
  std::size_t next = 0;  // offset of the following element (8-byte aligned)
};

/// Walks the elements of one buffer (the file, or an inflated compressed element).
class Reader {
 public:
  Reader(const std::string& buf, bool swap, const std::string& where) : buf_(buf), swap_(swap), where_(where) {}

  std::uint32_t u32(std::size_t at) const {
    std::uint32_t v = 0;
    std::memcpy(&v, buf_.data() + at, 4);
    return swap_ ? __builtin_bswap32(v) : v;
  }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(where_ + ": " + what + " (corrupted file)"); }

  /// The element whose tag is at `at`; it must end by `end`. Small elements (at most 4 bytes,
  /// packed in the tag) and normal ones (8-byte tag, data padded to 8 bytes) alike.
  Element element(std::size_t at, std::size_t end, const char* what) const {
    if (at + 8 > end) fail(std::string(what) + " is missing or runs past its array");
    const std::uint32_t tag = u32(at);
    Element e;
    if ((tag >> 16) != 0) {
      e.type = tag & 0xffff;
      e.size = tag >> 16;
      if (e.size > 4) fail(std::string(what) + " is a malformed small data element");
      e.data = at + 4;
      e.next = at + 8;
      return e;
    }
    e.type = tag;
    e.size = u32(at + 4);
    e.data = at + 8;
    if (e.size > end - e.data) fail(std::string(what) + " claims " + std::to_string(e.size) + " bytes past its array");
    e.next = std::min(end, e.data + ((e.size + 7) & ~std::size_t{7}));
    return e;
  }

  /// One array (miMATRIX) whose contents are [body, body + nbytes); `nested` inside a cell or
  /// struct, where an empty element (0 bytes) stands for an empty array.
  void array(std::size_t body, std::size_t nbytes, int depth, bool nested) const {
    if (nested && nbytes == 0) return;
    if (depth > kMaxDepth) fail("arrays are nested more than " + std::to_string(kMaxDepth) + " deep");
    const std::size_t end = body + nbytes;
    const Element flags = element(body, end, "an array's flags");
    if (flags.type != kUInt32 || flags.size != 8) fail("an array's flags are not 8 bytes of miUINT32");
    const std::uint32_t array_class = u32(flags.data) & 0xff;
    if (array_class == kFunctionClass) throw InputError(where_ + ": holds a function handle, which rths does not read");
    if (array_class == kOpaqueClass) {  // MATLAB objects (string, table, ...): no dimensions; matio skips them
      for (std::size_t p = flags.next; p < end;) p = element(p, end, "an object's part").next;
      return;
    }
    const Element dims = element(flags.next, end, "an array's dimensions");
    if (dims.type != kInt32 || dims.size % 4 != 0 || dims.size < 8 || dims.size / 4 > kMaxRank) {
      fail("an array's dimensions are not 2 to " + std::to_string(kMaxRank) + " miINT32 values");
    }
    // The number of values, saturating at +inf (never inf · 0): any zero dimension makes it 0.
    double values = 1.0;
    for (std::size_t k = 0; k < dims.size; k += 4) values *= static_cast<double>(u32(dims.data + k));
    for (std::size_t k = 0; k < dims.size; k += 4) values = u32(dims.data + k) == 0 ? 0.0 : values;
    const Element name = element(dims.next, end, "an array's name");
    if (name.type != kInt8) fail("an array's name is not miINT8 text");
    std::size_t p = name.next;
    const double room = static_cast<double>(end - std::min(end, p));  // bytes left for the contents
    if (array_class == kCellClass || array_class == kStructClass || array_class == kObjectClass) {
      double fields = 1.0;
      if (array_class == kObjectClass) p = element(p, end, "an object's class name").next;
      if (array_class != kCellClass) {
        const Element length = element(p, end, "a struct's field-name length");
        if (length.type != kInt32 || length.size != 4) fail("a struct's field-name length is not one miINT32");
        const Element names = element(length.next, end, "a struct's field names");
        const std::uint32_t name_length = u32(length.data);
        if (names.type != kInt8 || (name_length == 0 && names.size != 0)) fail("a struct's field names are malformed");
        fields = name_length == 0 ? 0.0 : static_cast<double>(names.size / name_length);
        p = names.next;
      }
      // Each cell, or each field of each element, is a whole array of at least an 8-byte tag.
      const double parts = values == 0.0 || fields == 0.0 ? 0.0 : values * fields;
      if (parts * 8.0 > room) fail("a cell or struct array claims more parts than its bytes can hold");
      for (std::size_t k = 0; k < static_cast<std::size_t>(parts); ++k) {
        const Element part = element(p, end, "a cell or field");
        if (part.type != kMatrix) fail("a cell or field is not an array");
        array(part.data, part.size, depth + 1, true);
        p = part.next;
      }
    } else if (array_class >= kCharClass && array_class <= kUInt64Class && array_class != kSparseClass) {
      if (values > room) fail("an array claims more values than its bytes can hold");
      if (array_class != kCharClass) {  // text may be UTF-8 (variable width); numbers are not
        // The real part, then (complex) the imaginary part: exactly one value of its type each.
        const bool complex = (u32(flags.data) & 0x0800) != 0;
        for (int part = 0; part < (complex ? 2 : 1); ++part) {
          const Element data = element(p, end, "an array's data");
          const std::size_t width = value_bytes(data.type);
          if (width == 0) fail("an array's data has no numeric type");
          if (static_cast<double>(data.size) != values * static_cast<double>(width)) {
            fail("an array's data holds " + std::to_string(data.size / width) + " values where its dimensions say " +
                 fmt_count(values));
          }
          p = data.next;
        }
      }
    }
    while (p < end) p = element(p, end, "an array's data").next;
  }

 private:
  const std::string& buf_;
  bool swap_;
  const std::string& where_;
};

/// Inflates one compressed element (at most kMaxInflatedBytes) or refuses it.
std::string inflate_element(const char* data, std::size_t nbytes, const std::string& where) {
  std::string inflated(std::min(kMaxInflatedBytes, std::max<std::size_t>(64, nbytes * 16)), '\0');
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw InputError(where + ": zlib failed to start");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
  z.avail_in = static_cast<uInt>(nbytes);
  int rc = Z_OK;
  std::size_t out = 0;
  while (rc == Z_OK) {
    if (out == inflated.size()) {
      if (inflated.size() >= kMaxInflatedBytes) break;
      inflated.resize(std::min(kMaxInflatedBytes, inflated.size() * 2));
    }
    z.next_out = reinterpret_cast<Bytef*>(inflated.data() + out);
    z.avail_out = static_cast<uInt>(inflated.size() - out);
    rc = inflate(&z, Z_NO_FLUSH);
    out = inflated.size() - z.avail_out;
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) {
    throw InputError(where + ": a compressed variable does not inflate (corrupted, or over " +
                     std::to_string(kMaxInflatedBytes >> 20) + " MB)");
  }
  inflated.resize(out);
  return inflated;
}

}  // namespace

void check_mat_file(const std::filesystem::path& path, const char* what) {
  const std::string where = std::string(what) + " '" + path.string() + "'";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + where);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 128) throw InputError(where + ": too short for a MATLAB file (no 128-byte header)");
  const bool swap = data[126] == 'M' && data[127] == 'I';
  if (!swap && !(data[126] == 'I' && data[127] == 'M')) throw InputError(where + ": not a MATLAB Level 5 or 7.3 file");
  std::uint16_t version = 0;
  std::memcpy(&version, data.data() + 124, 2);
  if (swap) version = __builtin_bswap16(version);
  if (version == 0x0200) return;  // v7.3: an HDF5 file, which matio reads through HDF5
  if (version != 0x0100) throw InputError(where + ": unknown MATLAB file version");
  const Reader file(data, swap, where);
  std::size_t at = 128;
  while (at + 8 <= data.size()) {
    const std::uint32_t type = file.u32(at);
    const std::size_t nbytes = file.u32(at + 4);
    if (nbytes > data.size() - at - 8) {
      throw InputError(where + ": an element claims " + std::to_string(nbytes) +
                       " bytes past the end of the file (truncated or corrupted)");
    }
    if (type == kCompressed) {
      const std::string inflated = inflate_element(data.data() + at + 8, nbytes, where);
      const Reader variable(inflated, swap, where);
      if (inflated.size() < 8 || variable.u32(4) > inflated.size() - 8) {
        throw InputError(where + ": a compressed variable is inconsistent (corrupted file)");
      }
      if (variable.u32(0) == kMatrix) variable.array(8, variable.u32(4), 0, false);
      at += 8 + nbytes;  // compressed elements are not padded
    } else {
      if (type == kMatrix) file.array(at + 8, nbytes, 0, false);
      at += 8 + ((nbytes + 7) & ~std::size_t{7});
    }
  }
}

}  // namespace rths::mat_file
