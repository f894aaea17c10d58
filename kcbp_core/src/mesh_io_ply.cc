// PLY (ASCII, binary little and big endian), read here rather than by CGAL 5.5, whose reader
// trusts the file: it indexed an empty element list, dereferenced a null pointer on integer
// coordinates, took any line 2 for the format line, and looped over every item or list entry
// a header claims, however many (a hang on one face claiming 4e9 indices). All found by the CI
// fuzz runs or beside them.
//
// Every number is checked: element counts within [0, 2^28], list lengths within [0, 2^20], and
// no more items or entries than the bytes left in the file could hold; coordinates of any
// numeric type; face indices integers below the vertex count. Elements other than "vertex" and
// "face" (and properties other than x, y, z and vertex_indices / vertex_index) are read past.
#include "mesh_readers.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "kcbp/error.h"

namespace kcbp::detail {
namespace {

enum class Format { kAscii, kLittle, kBig };

struct Type {
  int bytes = 0;  // 0: not a PLY type
  bool integer = false, is_signed = false;
};

Type type_of(const std::string& t) {
  if (t == "char" || t == "int8") return {1, true, true};
  if (t == "uchar" || t == "uint8") return {1, true, false};
  if (t == "short" || t == "int16") return {2, true, true};
  if (t == "ushort" || t == "uint16") return {2, true, false};
  if (t == "int" || t == "int32") return {4, true, true};
  if (t == "uint" || t == "uint32") return {4, true, false};
  if (t == "float" || t == "float32") return {4, false, true};
  if (t == "double" || t == "float64") return {8, false, true};
  return {};
}

struct Property {
  std::string name;
  Type type;
  bool list = false;
  Type count;  // of a list
};

struct Element {
  std::string name;
  long long items = 0;
  std::vector<Property> properties;
};

constexpr long long kMaxItems = 1ll << 28;

// An integer read as a double (list lengths and indices fit in 2^53), written as one.
std::string integer_text(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}
constexpr long long kMaxListLength = 1ll << 20;

// The values after the header, one at a time, in the file's format; every failure names the file.
class Values {
 public:
  Values(const std::string& path, std::string data, size_t at, Format format)
      : path_(path), data_(std::move(data)), at_(at), format_(format) {}

  size_t bytes_left() const { return data_.size() - at_; }

  double read(const Type& t, const char* what) {
    if (format_ == Format::kAscii) return read_ascii(t, what);
    if (bytes_left() < size_t(t.bytes)) fail(std::string("the file ends inside ") + what);
    unsigned char b[8];
    std::memcpy(b, data_.data() + at_, t.bytes);
    at_ += t.bytes;
    if (format_ == Format::kBig)
      for (int i = 0; i < t.bytes / 2; ++i) std::swap(b[i], b[t.bytes - 1 - i]);
    if (!t.integer) {
      if (t.bytes == 4) {
        float f;
        std::memcpy(&f, b, 4);
        return f;
      }
      double d;
      std::memcpy(&d, b, 8);
      return d;
    }
    uint64_t u = 0;
    for (int i = t.bytes - 1; i >= 0; --i) u = (u << 8) | b[i];
    if (t.is_signed && (u >> (8 * t.bytes - 1)) & 1) return double(int64_t(u) - (int64_t(1) << (8 * t.bytes)));
    return double(u);
  }

  [[noreturn]] void fail(const std::string& why) const { throw InputError(path_ + ": bad PLY file: " + why); }

 private:
  double read_ascii(const Type& t, const char* what) {
    while (at_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[at_]))) ++at_;
    if (at_ == data_.size()) fail(std::string("the file ends before ") + what);
    const size_t start = at_;
    while (at_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[at_]))) ++at_;
    const std::string word = data_.substr(start, at_ - start);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0') fail(std::string("expected a number for ") + what + ", got '" + word + "'");
    if (t.integer && (v != std::floor(v) || !std::isfinite(v))) fail(std::string("expected an integer for ") + what + ", got '" + word + "'");
    return v;
  }

  const std::string& path_;
  std::string data_;
  size_t at_;
  Format format_;
};

// The header, up to and including "end_header"; *data_at gets where the values start.
std::vector<Element> read_header(const std::string& path, const std::string& data, Format* format, size_t* data_at) {
  auto fail = [&](const std::string& why) { throw InputError(path + ": bad PLY header: " + why); };
  std::vector<Element> elements;
  size_t at = 0;
  for (int n = 1;; ++n) {
    const size_t eol = data.find('\n', at);
    if (eol == std::string::npos) fail("no 'end_header'");
    std::string line = data.substr(at, eol - at);
    at = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (n == 1) {
      if (line != "ply") throw InputError(path + ": not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (n == 2) {
      std::string name, version;
      words >> name >> version;
      if (word != "format" || version.empty()) fail("line 2 must be 'format ascii|binary_little_endian|binary_big_endian 1.0', got '" + line + "'");
      if (name == "ascii") *format = Format::kAscii;
      else if (name == "binary_little_endian") *format = Format::kLittle;
      else if (name == "binary_big_endian") *format = Format::kBig;
      else fail("line 2 must be 'format ascii|binary_little_endian|binary_big_endian 1.0', got '" + line + "'");
      continue;
    }
    const std::string where = " (line " + std::to_string(n) + ")";
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "end_header") {
      *data_at = at;
      return elements;
    }
    if (word == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      const bool digits = !count.empty() && count.size() <= 10 && count.find_first_not_of("0123456789") == std::string::npos;
      e.items = digits ? std::stoll(count) : -1;
      if (e.name.empty() || e.items < 0 || e.items > kMaxItems)
        fail("element '" + e.name + "' count must be an integer in [0, 2^28], got '" + count + "'" + where);
      elements.push_back(e);
      continue;
    }
    if (word == "property") {
      if (elements.empty()) fail("'property' before any 'element'" + where);
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.list = true, p.count = type_of(count_type), p.type = type_of(item_type);
        if (p.count.bytes == 0 || !p.count.integer || p.type.bytes == 0 || p.name.empty())
          fail("expected 'property list <integer type> <type> <name>', got '" + line + "'" + where);
      } else {
        words >> p.name;
        p.type = type_of(type);
        if (p.type.bytes == 0 || p.name.empty()) fail("expected 'property <type> <name>' with a PLY type, got '" + line + "'" + where);
      }
      elements.back().properties.push_back(p);
      continue;
    }
    fail("unknown header line '" + line + "'" + where);
  }
}

}  // namespace

void read_ply(const std::string& path, TriMesh& mesh) {
  std::ifstream in(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Format format = Format::kAscii;
  size_t data_at = 0;
  const std::vector<Element> elements = read_header(path, data, &format, &data_at);
  Values values(path, std::move(data), data_at, format);
  const Element* vertex_element = nullptr;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex" || e.name == "vertices";
    const bool is_face = e.name == "face" || e.name == "faces";
    // Each item takes at least one byte per property (ASCII: a digit and a separator): a count
    // beyond what is left in the file is a truncated or lying header, said before reading it.
    size_t min_bytes = 0;
    for (const Property& p : e.properties) min_bytes += p.list ? size_t(p.count.bytes) : size_t(p.type.bytes);
    if (format == Format::kAscii) min_bytes = 2 * e.properties.size();
    if (min_bytes > 0 && static_cast<unsigned long long>(e.items) > values.bytes_left() / min_bytes)
      values.fail("element '" + e.name + "' declares " + std::to_string(e.items) + " items, more than the rest of the file holds");
    int coordinate[3] = {-1, -1, -1};
    int indices = -1;
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      for (int a = 0; a < 3; ++a)
        if (is_vertex && !p.list && p.name == std::string(1, char('x' + a))) coordinate[a] = int(i);
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = int(i);
    }
    if (is_vertex) {
      if (coordinate[0] < 0 || coordinate[1] < 0 || coordinate[2] < 0) values.fail("element 'vertex' lacks an x, y or z property");
      if (vertex_element) values.fail("two vertex elements");
      vertex_element = &e;
    }
    if (is_face && e.items > 0 && indices < 0) values.fail("element 'face' lacks a 'vertex_indices' list");
    if (is_face && indices >= 0 && !e.properties[indices].type.integer) values.fail("the face vertex indices must be of an integer type");
    if (is_face && !vertex_element) values.fail("the faces come before the vertices");
    std::vector<uint32_t> face;
    for (long long item = 0; item < e.items; ++item) {
      glm::dvec3 v(0.0);
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        if (!p.list) {
          const double x = values.read(p.type, "a property value");
          for (int a = 0; a < 3; ++a)
            if (coordinate[a] == int(i)) v[a] = x;
          continue;
        }
        const double length = values.read(p.count, "a list length");
        if (length < 0 || length > kMaxListLength)
          values.fail("a list of element '" + e.name + "' item " + std::to_string(item) + " has length " + integer_text(length) +
                      ", outside [0, 2^20]");
        const size_t count = static_cast<size_t>(length);
        if (format != Format::kAscii && count > values.bytes_left() / size_t(p.type.bytes))
          values.fail("a list of element '" + e.name + "' item " + std::to_string(item) + " runs past the end of the file");
        if (int(i) == indices) face.clear();
        for (size_t j = 0; j < count; ++j) {
          const double x = values.read(p.type, "a list entry");
          if (int(i) != indices) continue;
          if (x < 0 || x >= double(mesh.vertices.size()))
            values.fail("face " + std::to_string(item) + " uses vertex " + integer_text(x) + " but the file has " +
                        std::to_string(mesh.vertices.size()) + " vertices");
          face.push_back(static_cast<uint32_t>(x));
        }
      }
      if (is_vertex) mesh.vertices.push_back(v);
      if (is_face) append_fan(mesh, face);
    }
  }
}

}  // namespace kcbp::detail
