#include "io/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "core/error.h"

namespace tofir::io {
namespace {

// Incremental SHA-256 through the EVP interface (the low-level SHA256_* calls are deprecated
// in OpenSSL 3).
class Hasher {
 public:
  Hasher() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    TOFIR_CHECK(ctx_ != nullptr && EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) == 1);
  }
  void Update(const void* data, std::size_t n) {
    TOFIR_CHECK(EVP_DigestUpdate(ctx_.get(), data, n) == 1);
  }
  std::string HexDigest() {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    TOFIR_CHECK(EVP_DigestFinal_ex(ctx_.get(), digest, &length) == 1);
    static const char kHex[] = "0123456789abcdef";
    std::string hex;
    for (unsigned int i = 0; i < length; ++i) {
      hex += kHex[digest[i] >> 4];
      hex += kHex[digest[i] & 15];
    }
    return hex;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx_;
};

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  Hasher h;
  h.Update(bytes.data(), bytes.size());
  return h.HexDigest();
}

std::string Sha256File(const std::string& path, uint64_t* size) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (f == nullptr) {
    throw core::Error(core::Location{path, 0, 0},
                      std::string("cannot read file: ") + std::strerror(errno));
  }
  Hasher h;
  std::vector<char> buffer(1 << 16);
  uint64_t total = 0;
  while (true) {
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), f.get());
    if (n > 0) h.Update(buffer.data(), n);
    total += n;
    if (n < buffer.size()) break;
  }
  if (std::ferror(f.get())) {
    throw core::Error(core::Location{path, 0, 0}, "cannot read file");
  }
  if (size != nullptr) *size = total;
  return h.HexDigest();
}

}  // namespace tofir::io
