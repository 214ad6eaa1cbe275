#include "io/png_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/threading.h"
#include "io/sha256.h"

namespace tofir::io {

struct FileBatch::Queue {
  struct File {
    std::string path;
    cv::Mat image;     // a PNG to encode (owning its pixels), or empty ...
    std::string text;  // ... and the contents as they are
  };
  std::vector<File> files;
};

namespace {

std::atomic<int64_t> g_encode_ns{0}, g_hash_ns{0}, g_write_ns{0};
std::atomic<uint64_t> g_bytes{0};

// Adds the CPU time this thread spends from construction to destruction to a counter (CPU, not
// wall time: steady on a loaded machine, and summed correctly over parallel threads).
class ScopedTimer {
 public:
  explicit ScopedTimer(std::atomic<int64_t>* total) : total_(total), start_(ThreadCpuNs()) {}
  ~ScopedTimer() { *total_ += ThreadCpuNs() - start_; }

 private:
  static int64_t ThreadCpuNs() {
    timespec t = {};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
  }
  std::atomic<int64_t>* total_;
  int64_t start_;
};

std::vector<uchar> EncodePng(const std::string& path, const cv::Mat& mat) {
  ScopedTimer timer(&g_encode_ns);
  // No IMWRITE_PNG_COMPRESSION: that switches OpenCV to libpng's adaptive filters (png_io.h).
  static const std::vector<int> kParams = {cv::IMWRITE_PNG_STRATEGY,
                                           cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", mat, bytes, kParams)) {
    throw core::Error(core::Location{path, 0, 0}, "PNG encoding failed");
  }
  return bytes;
}

// Writes bytes to a temporary file and renames it to `path`.
void WriteBytesAtomic(const std::string& path, const void* data, std::size_t size) {
  ScopedTimer timer(&g_write_ns);
  const std::string temp = TempPathFor(path);
  {
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (f == nullptr) {
      const int open_errno = errno;
      throw core::Error(core::Location{path, 0, 0},
                        std::string("cannot write file: ") + std::strerror(open_errno));
    }
    // errno is taken right after the call that failed: small files are only flushed at
    // fflush/fclose, so a full disk (ENOSPC) shows up there, not at fwrite.
    bool failed = false;
    int error = 0;
    auto fail = [&] {
      if (!failed) error = errno;  // the first failure's cause
      failed = true;
    };
    if (std::fwrite(data, 1, size, f) != size) fail();
    if (!failed && std::fflush(f) != 0) fail();
    if (std::fclose(f) != 0) fail();
    if (failed) {
      std::remove(temp.c_str());
      throw core::Error(
          core::Location{path, 0, 0},
          std::string("cannot write file: ") + (error != 0 ? std::strerror(error) : "short write"));
    }
  }
  CommitFile(temp, path);
  g_bytes += size;
}

// The queue of the batch open on this thread, if any.
thread_local FileBatch::Queue* t_queue = nullptr;

// An image as a PNG file: written now, or queued when a batch is open. `owned`: whether `mat`
// owns its pixels (else they are copied before queueing).
void WritePngMat(const std::string& path, const cv::Mat& mat, bool owned) {
  if (t_queue != nullptr) {
    t_queue->files.push_back({path, owned ? mat : mat.clone(), {}});
    return;
  }
  const std::vector<uchar> bytes = EncodePng(path, mat);
  WriteBytesAtomic(path, bytes.data(), bytes.size());
}

}  // namespace

std::string UniqueNameSuffix() {
  // pid, a hash of the host name and a random part drawn once per process (so that hosts and
  // containers whose processes share a pid, e.g. pid 1 in every Kubernetes pod, still differ),
  // then a counter (so that threads of one process differ). Names only: no file's contents
  // depend on it.
  static const std::string prefix = [] {
    char host[256] = {};
    if (::gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
    std::random_device device;
    const uint64_t random = (static_cast<uint64_t>(device()) << 32) ^ device();
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%ld-%08x-%016llx-", static_cast<long>(::getpid()),
                  static_cast<unsigned>(std::hash<std::string>()(host) & 0xffffffffu),
                  static_cast<unsigned long long>(random));
    return std::string(buf);
  }();
  static std::atomic<uint64_t> counter{0};
  return prefix + std::to_string(counter.fetch_add(1));
}

std::string TempPathFor(const std::string& final_path) {
  return final_path + ".tmp" + UniqueNameSuffix();
}

void CommitFile(const std::string& temp_path, const std::string& final_path) {
  std::error_code ec;
  std::filesystem::rename(temp_path, final_path, ec);
  if (ec) {
    std::filesystem::remove(temp_path, ec);
    throw core::Error(core::Location{final_path, 0, 0}, "cannot write file: " + ec.message());
  }
}

WriteTimes CumulativeWriteTimes() {
  WriteTimes t;
  t.encode_s = static_cast<double>(g_encode_ns.load()) * 1e-9;
  t.hash_s = static_cast<double>(g_hash_ns.load()) * 1e-9;
  t.write_s = static_cast<double>(g_write_ns.load()) * 1e-9;
  t.bytes = g_bytes.load();
  return t;
}

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::Error(core::Location{path, 0, 0}, "cannot read file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  if (t_queue != nullptr) {
    t_queue->files.push_back({path, cv::Mat(), contents});
    return;
  }
  WriteBytesAtomic(path, contents.data(), contents.size());
}

void WritePng16(const std::string& path, const core::ImageU16& image) {
  TOFIR_CHECK(image.channels() == 1);
  const cv::Mat mat(image.height(), image.width(), CV_16UC1, const_cast<uint16_t*>(image.data()));
  WritePngMat(path, mat, false);
}

void WritePng8(const std::string& path, const core::ImageU8& image) {
  TOFIR_CHECK(image.channels() == 1 || image.channels() == 3);
  cv::Mat mat(image.height(), image.width(), image.channels() == 1 ? CV_8UC1 : CV_8UC3,
              const_cast<uint8_t*>(image.data()));
  if (image.channels() == 3) {
    cv::Mat bgr;
    cv::cvtColor(mat, bgr, cv::COLOR_RGB2BGR);
    WritePngMat(path, bgr, true);
  } else {
    WritePngMat(path, mat, false);
  }
}

FileBatch::FileBatch() : queue_(std::make_unique<Queue>()) {
  TOFIR_CHECK(t_queue == nullptr);
  t_queue = queue_.get();
}

FileBatch::~FileBatch() { t_queue = nullptr; }

std::vector<WrittenFile> FileBatch::Commit(int threads) {
  std::vector<Queue::File> files = std::move(queue_->files);
  queue_->files.clear();
  const auto size_of = [&](std::size_t i) {
    const Queue::File& f = files[i];
    return f.image.empty() ? f.text.size() : f.image.total() * f.image.elemSize();
  };
  // Largest first, so that the files left for the last thread to finish are small ones.
  std::vector<std::size_t> order(files.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return size_of(a) > size_of(b); });

  std::vector<WrittenFile> written(files.size());
  std::vector<std::exception_ptr> errors(files.size());
  core::ParallelFor(static_cast<int64_t>(order.size()), 1, threads, [&](int64_t b, int64_t e) {
    for (int64_t k = b; k < e; ++k) {
      const std::size_t i = order[k];
      const Queue::File& f = files[i];
      try {
        std::vector<uchar> png;
        if (!f.image.empty()) png = EncodePng(f.path, f.image);
        const std::string_view bytes =
            f.image.empty()
                ? std::string_view(f.text)
                : std::string_view(reinterpret_cast<const char*>(png.data()), png.size());
        WrittenFile& w = written[i];
        w.path = f.path;
        w.bytes = bytes.size();
        {
          ScopedTimer timer(&g_hash_ns);
          w.sha256 = Sha256Hex(bytes);
        }
        WriteBytesAtomic(f.path, bytes.data(), bytes.size());
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  });
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return written;
}

}  // namespace tofir::io
