# Generic file formats, no physics: atomic files, PNG 8/16 (OpenCV), SHA-256 (OpenSSL).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

add_library(tofir_io STATIC
  atomic_file.cc
  folders.cc
  png_io.cc
  png_read.cc
  sha256.cc
  write_times.cc
)
target_link_libraries(tofir_io
  PUBLIC tofir_core
  PRIVATE ${OpenCV_LIBS} OpenSSL::Crypto TBB::tbb tofir_warnings)
