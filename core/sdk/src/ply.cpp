#include "surfscout/sdk/ply.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>

#include "surfscout/sdk/files.hpp"
#include "surfscout/sdk/format.hpp"
#include "surfscout/sdk/memory_budget.hpp"

namespace surfscout {
namespace {

// ---------------------------------------------------------------- writing

/// Appends `value` in little-endian byte order whatever the host's order.
template <class T>
void appendLittleEndian(std::string& out, T value) {
  static_assert(std::is_arithmetic_v<T>);
  using Bits = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                                  std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
  const auto bits = std::bit_cast<Bits>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
  }
}

void appendFloat(std::string& out, double value) {
  appendLittleEndian(out, static_cast<float>(value));
}

// ---------------------------------------------------------------- reading

enum class Format { kAscii, kBinaryLittleEndian };

enum class Scalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<Scalar> parseScalar(const std::string& name) {
  static const std::pair<const char*, Scalar> kNames[] = {
      {"char", Scalar::kInt8},      {"int8", Scalar::kInt8},       {"uchar", Scalar::kUint8},
      {"uint8", Scalar::kUint8},    {"short", Scalar::kInt16},     {"int16", Scalar::kInt16},
      {"ushort", Scalar::kUint16},  {"uint16", Scalar::kUint16},   {"int", Scalar::kInt32},
      {"int32", Scalar::kInt32},    {"uint", Scalar::kUint32},     {"uint32", Scalar::kUint32},
      {"float", Scalar::kFloat32},  {"float32", Scalar::kFloat32}, {"double", Scalar::kFloat64},
      {"float64", Scalar::kFloat64}};
  for (const auto& [text, scalar] : kNames) {
    if (name == text) return scalar;
  }
  return std::nullopt;
}

std::size_t sizeOf(Scalar scalar) {
  switch (scalar) {
    case Scalar::kInt8:
    case Scalar::kUint8:
      return 1;
    case Scalar::kInt16:
    case Scalar::kUint16:
      return 2;
    case Scalar::kInt32:
    case Scalar::kUint32:
    case Scalar::kFloat32:
      return 4;
    case Scalar::kFloat64:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Scalar type = Scalar::kFloat32;
  std::optional<Scalar> list_count_type;  // set for `property list COUNT ITEM name`
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
};

/// Reads a file's data section value by value, in either format.
class DataReader {
 public:
  DataReader(const std::filesystem::path& file, Format format, std::string data)
      : file_(file), format_(format), data_(std::move(data)) {}

  /// Reads one value of row `row` of `element` (which error messages name).
  double read(Scalar type, const Element& element, std::size_t row) {
    return format_ == Format::kAscii ? readAscii(element, row) : readBinary(type, element, row);
  }

  /// Bytes not read yet: every row takes at least one, so no more rows than
  /// this can follow, whatever the header claims.
  std::size_t remainingBytes() const { return data_.size() - pos_; }

  /// True when data follows what the header declared (ASCII: anything but
  /// white space): the counts in the header are wrong.
  bool hasTrailingData() const {
    if (format_ != Format::kAscii) return pos_ < data_.size();
    return std::any_of(data_.begin() + static_cast<std::ptrdiff_t>(pos_), data_.end(),
                       [](char c) { return !std::isspace(static_cast<unsigned char>(c)); });
  }

 private:
  std::string where(const Element& element, std::size_t row) const {
    return element.name + " " + std::to_string(row) + " of " + std::to_string(element.count);
  }

  double readBinary(Scalar type, const Element& element, std::size_t row) {
    const std::size_t size = sizeOf(type);
    if (pos_ + size > data_.size()) {
      throw PlyError(file_.string() + ": data ends early, at " + where(element, row));
    }
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < size; ++i) {
      bits |= std::uint64_t{static_cast<unsigned char>(data_[pos_ + i])} << (8 * i);
    }
    pos_ += size;
    switch (type) {
      case Scalar::kInt8:
        return static_cast<std::int8_t>(bits);
      case Scalar::kUint8:
        return static_cast<std::uint8_t>(bits);
      case Scalar::kInt16:
        return static_cast<std::int16_t>(bits);
      case Scalar::kUint16:
        return static_cast<std::uint16_t>(bits);
      case Scalar::kInt32:
        return static_cast<std::int32_t>(bits);
      case Scalar::kUint32:
        return static_cast<std::uint32_t>(bits);
      case Scalar::kFloat32:
        return std::bit_cast<float>(static_cast<std::uint32_t>(bits));
      case Scalar::kFloat64:
        return std::bit_cast<double>(bits);
    }
    return 0;
  }

  double readAscii(const Element& element, std::size_t row) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ == data_.size()) {
      throw PlyError(file_.string() + ": data ends early, at " + where(element, row));
    }
    std::size_t end = pos_;
    while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
    const char* first = data_.data() + pos_;
    const char* last = data_.data() + end;
    pos_ = end;
    if (*first == '+') ++first;  // from_chars rejects a leading '+'
    double value = 0;
    const auto [stop, error] = std::from_chars(first, last, value);
    if (error == std::errc::result_out_of_range && stop == last) {
      // "1e999" and "1e-999" are numbers too; strtod rounds them to inf and 0.
      return std::strtod(std::string(first, last).c_str(), nullptr);
    }
    if (error != std::errc() || stop != last) {
      throw PlyError(file_.string() + ": '" + std::string(first, last) + "' is not a number, at " +
                     where(element, row));
    }
    return value;
  }

  const std::filesystem::path& file_;
  Format format_;
  std::string data_;
  std::size_t pos_ = 0;
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  return {std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
}

/// Parses the header; leaves `in` at the first data byte.
/// Where the data starts once readHeader has read `in` up to it, in a text of
/// `size` bytes (an end_header with no line end leaves `in` at its end).
std::size_t dataStart(std::istream& in, std::size_t size) {
  const std::streamoff at = in.tellg();
  return at < 0 ? size : static_cast<std::size_t>(at);
}

Header readHeader(const std::filesystem::path& file, std::istream& in) {
  const auto fail = [&](int line_number, const std::string& rule) {
    return PlyError(file.string() + ":" + std::to_string(line_number) + ": " + rule);
  };
  std::string line;
  int line_number = 1;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) {
    throw fail(1, "not a PLY file: the first line must be 'ply'");
  }
  Header header;
  bool has_format = false;
  while (true) {
    ++line_number;
    if (!std::getline(in, line)) throw fail(line_number, "the header has no 'end_header' line");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (w.size() != 1) throw fail(line_number, "unexpected text after 'end_header'");
      break;
    }
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") {
        throw fail(line_number, "'" + line + "': expected 'format <type> 1.0'");
      }
      if (w[1] == "ascii") {
        header.format = Format::kAscii;
      } else if (w[1] == "binary_little_endian") {
        header.format = Format::kBinaryLittleEndian;
      } else {
        throw fail(line_number, "format '" + w[1] +
                                    "' is not supported (supported: ascii, binary_little_endian)");
      }
      has_format = true;
    } else if (w[0] == "element") {
      std::size_t count = 0;
      if (w.size() != 3 || std::from_chars(w[2].data(), w[2].data() + w[2].size(), count).ptr !=
                               w[2].data() + w[2].size()) {
        throw fail(line_number, "'" + line + "': expected 'element <name> <count>'");
      }
      header.elements.push_back(Element{w[1], count, {}});
    } else if (w[0] == "property") {
      if (header.elements.empty()) {
        throw fail(line_number, "'" + line + "': a property must follow an element line");
      }
      Property property;
      if (w.size() == 5 && w[1] == "list") {
        const auto count_type = parseScalar(w[2]);
        const auto item_type = parseScalar(w[3]);
        if (!count_type || !item_type) {
          throw fail(line_number, "'" + line + "': unknown property type");
        }
        property = Property{w[4], *item_type, count_type};
      } else if (w.size() == 3) {
        const auto type = parseScalar(w[1]);
        if (!type) throw fail(line_number, "'" + line + "': unknown property type '" + w[1] + "'");
        property = Property{w[2], *type, std::nullopt};
      } else {
        throw fail(line_number, "'" + line +
                                    "': expected 'property <type> <name>' or 'property list "
                                    "<count type> <item type> <name>'");
      }
      header.elements.back().properties.push_back(property);
    } else {
      throw fail(line_number, "unknown header keyword '" + w[0] + "'");
    }
  }
  if (!has_format) throw PlyError(file.string() + ": the header has no 'format' line");
  return header;
}

/// The fewest bytes a row of `element` can take: binary, the scalar sizes
/// and each list's count; ASCII, a character and a separator per value.
std::size_t minRowBytes(const Element& element, Format format) {
  std::size_t bytes = 0;
  for (const Property& p : element.properties) {
    bytes += format == Format::kAscii ? 2 : sizeOf(p.list_count_type.value_or(p.type));
  }
  return std::max<std::size_t>(bytes, 1);
}

/// Refuses a header whose counts need more data than the file holds, before
/// anything is allocated for them (a 400-byte file may claim 10^12 faces).
void requireCountsFit(const std::filesystem::path& file, const Header& header,
                      std::size_t data_bytes) {
  double needed = 0;
  for (const Element& element : header.elements) {
    needed += static_cast<double>(element.count) *
              static_cast<double>(minRowBytes(element, header.format));
    if (needed > static_cast<double>(data_bytes)) {
      throw PlyError(file.string() + ": the header declares " + std::to_string(element.count) +
                     " " + element.name + " rows, which need at least " +
                     std::to_string(static_cast<std::uint64_t>(needed)) +
                     " bytes of data with the elements before them; the file has " +
                     std::to_string(data_bytes) +
                     " after its header (truncated, or a wrong count)");
    }
  }
}

/// Index of property `name` among the scalar properties of `element`, or -1.
int indexOf(const Element& element, const char* name) {
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    const Property& p = element.properties[i];
    if (p.name == name && !p.list_count_type) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

void writeSurfacePly(const std::filesystem::path& file, const std::vector<SurfacePoint>& points) {
  std::string bytes =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment surfscout surface points: metres in W, unit normals towards free space, "
      "confidence in [0, 1]\n"
      "element vertex " +
      std::to_string(points.size()) +
      "\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property float confidence\n"
      "end_header\n";
  bytes.reserve(bytes.size() + points.size() * 7 * sizeof(float));
  for (const SurfacePoint& point : points) {
    for (int a = 0; a < 3; ++a) appendFloat(bytes, point.p_W[a]);
    for (int a = 0; a < 3; ++a) appendFloat(bytes, point.normal_W[a]);
    appendFloat(bytes, point.confidence);
  }
  writeFileAtomically(file, bytes);
}

std::vector<SurfacePoint> readSurfacePly(const std::filesystem::path& file) {
  // A regular file is sized before it is read; a pipe or a device is read up
  // to a limit. Its points may take up to twice the file's bytes again.
  std::string bytes;
  try {
    bytes = readFileLimited(file, static_cast<std::size_t>(memoryBudget().bytes / 3), "PLY file",
                            kMaxStreamBytes);
  } catch (const FileReadError& e) {
    throw PlyError(e.what());
  }
  std::istringstream in(bytes);
  const Header header = readHeader(file, in);
  const std::size_t data_start = dataStart(in, bytes.size());
  requireCountsFit(file, header, bytes.size() - data_start);
  DataReader reader(file, header.format, bytes.substr(data_start));
  bytes = std::string();

  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  for (const Element& element : header.elements) {
    const bool is_vertex = element.name == "vertex";
    std::array<int, 7> slot{};  // property index of x y z nx ny nz confidence, or -1
    const char* kNames[] = {"x", "y", "z", "nx", "ny", "nz", "confidence"};
    for (std::size_t k = 0; k < slot.size(); ++k) slot[k] = indexOf(element, kNames[k]);
    if (is_vertex && (slot[0] < 0 || slot[1] < 0 || slot[2] < 0)) {
      throw PlyError(file.string() + ": the vertex element needs scalar properties x, y and z");
    }
    const bool has_normals = slot[3] >= 0 && slot[4] >= 0 && slot[5] >= 0;

    std::vector<SurfacePoint> points;
    if (is_vertex) {
      points.reserve(
          std::min(element.count, reader.remainingBytes() / minRowBytes(element, header.format)));
    }
    std::array<double, 7> values{};
    for (std::size_t row = 0; row < element.count; ++row) {
      values.fill(kNan);
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        const Property& property = element.properties[i];
        if (property.list_count_type) {
          const double n = reader.read(*property.list_count_type, element, row);
          if (!(n >= 0 && n == std::floor(n))) {
            throw PlyError(file.string() + ": list length " + std::to_string(n) + " of " +
                           element.name + " " + std::to_string(row) + " is not a count");
          }
          // Every entry takes at least a byte (ASCII counts are not held to
          // their declared type's range, so this is the bound).
          if (n > static_cast<double>(reader.remainingBytes())) {
            throw PlyError(file.string() + ": list length " + formatNumber(n) + " of " +
                           element.name + " " + std::to_string(row) + " is more than the " +
                           std::to_string(reader.remainingBytes()) + " bytes left in the file");
          }
          for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
            reader.read(property.type, element, row);
          }
          continue;
        }
        const double value = reader.read(property.type, element, row);
        for (std::size_t k = 0; k < slot.size(); ++k) {
          if (slot[k] == static_cast<int>(i)) values[k] = value;
        }
      }
      if (!is_vertex) continue;
      SurfacePoint point;
      point.p_W = Vec3(values[0], values[1], values[2]);
      point.normal_W = has_normals ? Vec3(values[3], values[4], values[5]) : Vec3::Constant(kNan);
      point.confidence = values[6];
      points.push_back(point);
    }
    // Whatever follows the vertices (faces, say) is not needed; when nothing
    // should follow, more data means the vertex count is wrong.
    if (is_vertex) {
      if (&element == &header.elements.back() && reader.hasTrailingData()) {
        throw PlyError(file.string() + ": data continues after the " +
                       std::to_string(element.count) +
                       " vertices the header declares (a wrong 'element vertex' count?)");
      }
      return points;
    }
  }
  throw PlyError(file.string() + ": the file has no 'vertex' element");
}

void checkPlyCounts(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw PlyError(file.string() + ": cannot open for reading");
  // The header is read from its first bytes only: a header longer than this
  // is not a PLY file anyone wrote.
  constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;
  std::string head(kMaxHeaderBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::istringstream header_in(head);
  const Header header = readHeader(file, header_in);
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (error) throw PlyError(file.string() + ": cannot be sized: " + error.message());
  requireCountsFit(file, header,
                   size - std::min<std::size_t>(size, dataStart(header_in, head.size())));
}

void writeMeshPly(const std::filesystem::path& file, const TriangleMesh& mesh,
                  const std::vector<Rgb>& colors) {
  if (colors.size() != mesh.vertices.size()) {
    throw PlyError(file.string() + ": " + std::to_string(colors.size()) + " colours for " +
                   std::to_string(mesh.vertices.size()) + " vertices; need one per vertex");
  }
  std::string bytes =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment surfscout surface mesh: metres in W\n"
      "element vertex " +
      std::to_string(mesh.vertices.size()) +
      "\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face " +
      std::to_string(mesh.triangles.size()) +
      "\n"
      "property list uchar int vertex_indices\n"
      "end_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int a = 0; a < 3; ++a) appendLittleEndian(bytes, mesh.vertices[i][a]);
    appendLittleEndian(bytes, colors[i].red);
    appendLittleEndian(bytes, colors[i].green);
    appendLittleEndian(bytes, colors[i].blue);
  }
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    appendLittleEndian(bytes, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) appendLittleEndian(bytes, std::int32_t{triangle[k]});
  }
  writeFileAtomically(file, bytes);
}

}  // namespace surfscout
