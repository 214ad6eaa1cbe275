// The importer's checks of the file, the GLB container and the raw JSON: everything tinygltf
// and the conversion rely on is bounded and in range before they run (docs/gltf.md "Import").
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "scenes/gltf/gltf_importer.h"

namespace tofir::scenes::gltf {
namespace {

namespace fs = std::filesystem;

// Bytes that base64 text of this length decodes to (padding '=' excluded).
uint64_t Base64DecodedSize(const std::string& payload) {
  std::size_t n = payload.size();
  while (n > 0 && payload[n - 1] == '=') --n;
  return (uint64_t{n} * 3) / 4;
}

// A scheme is ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" (RFC 3986, 3.1).
bool HasScheme(const std::string& uri, std::string* scheme) {
  const std::size_t colon = uri.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (std::size_t i = 1; i < colon; ++i) {
    const char c = uri[i];
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') {
      return false;
    }
  }
  *scheme = uri.substr(0, colon);
  return true;
}

}  // namespace

// True when `p` equals `root` or lies below it (both absolute and lexically normal).
bool IsInside(const fs::path& p, const fs::path& root) {
  auto pi = p.begin();
  for (auto ri = root.begin(); ri != root.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // the empty last element of "dir/"
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

uint32_t ReadU32(const std::vector<uint8_t>& bytes, std::size_t at) {
  return static_cast<uint32_t>(bytes[at]) | (static_cast<uint32_t>(bytes[at + 1]) << 8) |
         (static_cast<uint32_t>(bytes[at + 2]) << 16) |
         (static_cast<uint32_t>(bytes[at + 3]) << 24);
}

void Importer::CheckFileAndRoot() {
  std::error_code ec;
  const fs::file_status st = fs::status(path_, ec);
  if (ec || !fs::exists(st)) Fail("file not found");
  if (!fs::is_regular_file(st)) Fail("not a regular file");
  const fs::path file = fs::canonical(path_, ec);
  if (ec) Fail("cannot resolve the path: " + ec.message());
  file_dir_ = file.parent_path();
  if (options_.asset_root.empty()) {
    root_ = file_dir_;
  } else {
    root_ = fs::canonical(options_.asset_root, ec);
    if (ec || !fs::is_directory(root_)) {
      Fail("asset folder '" + options_.asset_root + "' does not exist");
    }
    if (!IsInside(file, root_)) Fail("file lies outside the asset folder " + root_.string());
  }
}

void Importer::ReadBytes() {
  std::error_code ec;
  const uint64_t size = fs::file_size(path_, ec);
  if (ec) Fail("cannot read: " + ec.message());
  const uint64_t limit =
      std::min<uint64_t>(options_.limits.max_file_bytes, std::numeric_limits<uint32_t>::max());
  if (size > limit) {
    Fail("file is " + std::to_string(size) + " bytes, more than the limit of " +
         std::to_string(limit));
  }
  bytes_.resize(size);
  std::ifstream in(path_, std::ios::binary);
  if (size > 0) in.read(reinterpret_cast<char*>(bytes_.data()), static_cast<std::streamsize>(size));
  if (!in) Fail("cannot read the file");
}

// GLB layout (glTF 2.0, 4.4): 12-byte header (magic, version, length), then chunks of
// (length, type, payload padded to 4 bytes): JSON first, then an optional BIN.
void Importer::SplitGlb() {
  const uint64_t size = bytes_.size();
  if (size < 20) {
    Fail("truncated GLB: " + std::to_string(size) +
         " bytes, less than the 20 of the header and the JSON chunk header");
  }
  const uint32_t version = ReadU32(bytes_, 4);
  const uint32_t length = ReadU32(bytes_, 8);
  if (version != 2) Fail("GLB version " + std::to_string(version) + " is not supported (only 2)");
  if (length > size) {
    Fail("truncated GLB: the header says " + std::to_string(length) + " bytes, the file has " +
         std::to_string(size));
  }
  if (length < size) {
    Fail("GLB header says " + std::to_string(length) + " bytes but the file has " +
         std::to_string(size));
  }
  const uint64_t json_size = ReadU32(bytes_, 12);
  if (ReadU32(bytes_, 16) != kGlbChunkJson) Fail("the first GLB chunk is not JSON");
  if (json_size == 0 || json_size % 4 != 0) {
    Fail("GLB JSON chunk length " + std::to_string(json_size) + " is not a positive multiple of 4");
  }
  if (20 + json_size > length) {
    Fail("truncated GLB: the JSON chunk of " + std::to_string(json_size) +
         " bytes runs past the end of the file");
  }
  json_begin_ = 20;
  json_size_ = json_size;
  const uint64_t bin_at = 20 + json_size;
  if (bin_at == length) return;
  if (bin_at + 8 > length) Fail("truncated GLB: incomplete chunk header after the JSON chunk");
  const uint64_t bin_size = ReadU32(bytes_, bin_at);
  if (ReadU32(bytes_, bin_at + 4) != kGlbChunkBin) {
    Fail("the second GLB chunk is not BIN (tofir reads no other chunk types)");
  }
  if (bin_size == 0 || bin_size % 4 != 0) {
    Fail("GLB BIN chunk length " + std::to_string(bin_size) + " is not a positive multiple of 4");
  }
  if (bin_at + 8 + bin_size > length) {
    Fail("truncated GLB: the BIN chunk of " + std::to_string(bin_size) +
         " bytes runs past the end of the file");
  }
  bin_size_ = bin_size;
}

Importer::Path Importer::CheckUri(const std::string& uri, const std::string& what,
                                  bool must_exist) const {
  if (uri.empty()) Fail(what + ": empty uri");
  if (uri.compare(0, 5, "data:") == 0) {
    if (!tinygltf::IsDataURI(uri)) {
      Fail(what + ": unsupported data: URI '" + Clip(uri, 60) + "' (base64 only)");
    }
    return {};
  }
  std::string scheme;
  if (HasScheme(uri, &scheme)) {
    Fail(what + ": uri '" + Clip(uri) + "' uses the scheme '" + scheme +
         ":'; only relative paths inside the asset folder and data: URIs are allowed");
  }
  // Decoded exactly as tinygltf decodes it before opening the file.
  const std::string decoded = UrlDecode(uri);
  if (decoded.find('\0') != std::string::npos) Fail(what + ": uri '" + Clip(uri) + "' holds NUL");
  if (decoded.find('\\') != std::string::npos) {
    Fail(what + ": uri '" + Clip(uri) + "' holds a backslash (URIs use '/')");
  }
  if (decoded[0] == '/') {
    Fail(what + ": uri '" + Clip(uri) + "' is an absolute path; it must be relative to the file");
  }
  const Path p = (file_dir_ / decoded).lexically_normal();
  if (!IsInside(p, root_)) {
    Fail(what + ": uri '" + Clip(uri) + "' resolves to " + p.string() +
         ", outside the asset folder " + root_.string());
  }
  std::error_code ec;
  if (fs::exists(p, ec)) {
    const Path canon = fs::canonical(p, ec);
    if (ec || !IsInside(canon, root_)) {
      Fail(what + ": uri '" + Clip(uri) + "' leads through a symlink to " + canon.string() +
           ", outside the asset folder " + root_.string());
    }
    if (!fs::is_regular_file(canon, ec)) Fail(what + ": " + p.string() + " is not a regular file");
  } else if (must_exist) {
    Fail(what + ": file not found: " + p.string());
  }
  return p;
}

// Checks on the raw JSON that make the tinygltf load and everything after it safe: nesting
// depth, required extensions, URIs, sizes and limits, buffer view ranges.
void Importer::PreValidate(const Json& doc) const {
  if (!doc.is_object()) Fail("the glTF JSON is not an object");
  CheckNestingDepth(doc);
  const Json& required = ArrayField(doc, "extensionsRequired");
  if (!required.empty()) {
    Fail("requires extension " + Clip(required.front().dump(), 60) +
         ", which tofir does not support");
  }
  const std::vector<uint64_t> buffer_bytes = CheckBuffers(doc);
  CheckBufferViews(doc, buffer_bytes);
  CheckImages(doc);
  CheckAccessors(doc);
}

// Nesting depth, without recursion.
void Importer::CheckNestingDepth(const Json& doc) const {
  std::vector<std::pair<const Json*, int>> stack{{&doc, 1}};
  while (!stack.empty()) {
    const auto [j, depth] = stack.back();
    stack.pop_back();
    if (depth > kMaxJsonDepth) Fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth));
    if (j->is_structured()) {
      for (const Json& child : *j) stack.push_back({&child, depth + 1});
    }
  }
}

const Json& Importer::ArrayField(const Json& doc, const char* key) const {
  static const Json kEmpty = Json::array();
  const auto it = doc.find(key);
  if (it == doc.end()) return kEmpty;
  if (!it->is_array()) Fail(std::string("'") + key + "' is not an array");
  return *it;
}

uint64_t Importer::UintField(const Json& o, const char* key, bool required, uint64_t fallback,
                             const std::string& what) const {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) Fail(what + ": '" + key + "' is missing");
    return fallback;
  }
  if (!it->is_number_unsigned()) {
    Fail(what + ": '" + key + "' must be a non-negative integer, got " + Clip(it->dump(), 40));
  }
  return it->get<uint64_t>();
}

bool Importer::StringField(const Json& o, const char* key, const std::string& what,
                           std::string* out) const {
  const auto it = o.find(key);
  if (it == o.end()) return false;
  if (!it->is_string()) Fail(what + ": '" + key + "' is not a string");
  *out = it->get<std::string>();
  return true;
}

std::vector<uint64_t> Importer::CheckBuffers(const Json& doc) const {
  const GltfLimits& limits = options_.limits;
  const Json& buffers = ArrayField(doc, "buffers");
  std::vector<uint64_t> buffer_bytes;
  uint64_t total = 0;
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const std::string what = "buffer " + std::to_string(i);
    const Json& b = buffers[i];
    if (!b.is_object()) Fail(what + " is not an object");
    const uint64_t n = UintField(b, "byteLength", true, 0, what);
    if (n == 0) Fail(what + ": byteLength must be at least 1");
    if (n > limits.max_buffer_bytes) {
      Fail(what + ": byteLength " + std::to_string(n) + " exceeds the limit of " +
           std::to_string(limits.max_buffer_bytes) + " bytes");
    }
    total += n;
    if (total > limits.max_total_buffer_bytes) {
      Fail("buffers hold more than the limit of " + std::to_string(limits.max_total_buffer_bytes) +
           " bytes");
    }
    CheckBufferSource(b, n, i, what);
    buffer_bytes.push_back(n);
  }
  return buffer_bytes;
}

// A buffer's bytes come from the GLB BIN chunk (the first buffer of a GLB, without uri), a
// data: URI or a file; each must hold exactly byteLength bytes (`bytes`).
void Importer::CheckBufferSource(const Json& b, uint64_t n, std::size_t i,
                                 const std::string& what) const {
  std::string uri;
  if (!StringField(b, "uri", what, &uri)) {
    if (!is_glb_ || i != 0) Fail(what + " has no uri (only a GLB's first buffer may omit it)");
    if (n > bin_size_) {
      Fail(what + ": byteLength " + std::to_string(n) + " is larger than the GLB BIN chunk (" +
           std::to_string(bin_size_) + " bytes)");
    }
    return;
  }
  const Path file = CheckUri(uri, what, /*must_exist=*/true);
  if (file.empty()) {
    const uint64_t decoded = Base64DecodedSize(uri.substr(uri.find(',') + 1));
    if (decoded != n) {
      Fail(what + ": data: URI holds " + std::to_string(decoded) + " bytes, byteLength says " +
           std::to_string(n));
    }
  } else {
    std::error_code ec;
    const uint64_t size = fs::file_size(file, ec);
    if (ec || size != n) {
      Fail(what + ": " + file.string() + " has " + std::to_string(size) +
           " bytes, byteLength says " + std::to_string(n));
    }
  }
}

void Importer::CheckBufferViews(const Json& doc, const std::vector<uint64_t>& buffer_bytes) const {
  const Json& views = ArrayField(doc, "bufferViews");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string what = "bufferView " + std::to_string(i);
    const Json& v = views[i];
    if (!v.is_object()) Fail(what + " is not an object");
    const uint64_t buffer = UintField(v, "buffer", true, 0, what);
    if (buffer >= buffer_bytes.size()) {
      Fail(what + ": buffer " + std::to_string(buffer) + " does not exist");
    }
    const uint64_t offset = UintField(v, "byteOffset", false, 0, what);
    const uint64_t length = UintField(v, "byteLength", true, 0, what);
    const uint64_t size = buffer_bytes[buffer];
    if (length == 0 || offset > size || length > size - offset) {
      Fail(what + ": bytes [" + std::to_string(offset) + ", " + std::to_string(offset + length) +
           ") lie outside buffer " + std::to_string(buffer) + " (" + std::to_string(size) +
           " bytes)");
    }
    UintField(v, "byteStride", false, 0, what);
  }
}

void Importer::CheckImages(const Json& doc) const {
  const Json& images = ArrayField(doc, "images");
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string what = "image " + std::to_string(i);
    if (!images[i].is_object()) Fail(what + " is not an object");
    std::string uri;
    if (StringField(images[i], "uri", what, &uri)) CheckUri(uri, what, /*must_exist=*/false);
  }
}

void Importer::CheckAccessors(const Json& doc) const {
  const GltfLimits& limits = options_.limits;
  const Json& accessors = ArrayField(doc, "accessors");
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const std::string what = "accessor " + std::to_string(i);
    if (!accessors[i].is_object()) Fail(what + " is not an object");
    const uint64_t count = UintField(accessors[i], "count", true, 0, what);
    if (count == 0) Fail(what + ": count must be at least 1");
    if (count > limits.max_accessor_count) {
      Fail(what + ": count " + std::to_string(count) + " exceeds the limit of " +
           std::to_string(limits.max_accessor_count));
    }
    UintField(accessors[i], "byteOffset", false, 0, what);
  }
}

}  // namespace tofir::scenes::gltf
