// SHA-256 digests (OpenSSL's libcrypto) as lower-case hex, for dataset manifests.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace tofir::io {

std::string Sha256Hex(std::string_view bytes);
// The digest of a file's contents; core::Error naming the file when it cannot be read.
// `size` (optional) receives its length in bytes.
std::string Sha256File(const std::string& path, uint64_t* size = nullptr);

}  // namespace tofir::io
