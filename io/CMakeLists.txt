# Generic file formats, no physics: atomic files, PNG 8/16 (OpenCV), PLY vertices, SHA-256
# (OpenSSL), MCAP + CDR and ROS 2 messages (zlib CRC-32).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(ZLIB REQUIRED)  # CRC-32 of MCAP files

add_library(tofir_io STATIC
  atomic_file.cc
  folders.cc
  mcap/cdr_writer.cc
  mcap/mcap_writer.cc
  png_io.cc
  ply_read.cc
  png_read.cc
  ros2/message_definitions.cc
  ros2/messages.cc
  sha256.cc
  write_times.cc
)
target_link_libraries(tofir_io
  PUBLIC tofir_core
  PRIVATE ${OpenCV_LIBS} OpenSSL::Crypto ZLIB::ZLIB TBB::tbb tofir_warnings)
