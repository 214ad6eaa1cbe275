#include "io/png_io.h"

#include <algorithm>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/threading.h"
#include "io/sha256.h"
#include "io/write_times.h"

namespace tofir::io {

struct FileBatch::Queue : internal::WriteQueue {
  void QueueText(const std::string& path, const std::string& contents) override {
    files.push_back({path, cv::Mat(), contents});
  }

  struct File {
    std::string path;
    cv::Mat image;     // a PNG to encode (owning its pixels), or empty ...
    std::string text;  // ... and the contents as they are
  };
  std::vector<File> files;
};

namespace {

std::vector<uchar> EncodePng(const std::string& path, const cv::Mat& mat) {
  internal::ScopedCpuTimer timer(&internal::Counters().encode_ns);
  // No IMWRITE_PNG_COMPRESSION: that switches OpenCV to libpng's adaptive filters (png_io.h).
  static const std::vector<int> kParams = {cv::IMWRITE_PNG_STRATEGY,
                                           cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", mat, bytes, kParams)) {
    throw core::Error(core::Location{path, 0, 0}, "PNG encoding failed");
  }
  return bytes;
}

// The bytes of an encoded PNG as one piece for WriteBytesAtomic.
std::string_view BytesOf(const std::vector<uchar>& png) {
  return std::string_view(reinterpret_cast<const char*>(png.data()), png.size());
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
  WriteBytesAtomic(path, {BytesOf(bytes)});
}

}  // namespace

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
  internal::ThreadWriteQueue() = queue_.get();
}

FileBatch::~FileBatch() {
  t_queue = nullptr;
  internal::ThreadWriteQueue() = nullptr;
}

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
        const std::string_view bytes = f.image.empty() ? std::string_view(f.text) : BytesOf(png);
        WrittenFile& w = written[i];
        w.path = f.path;
        w.bytes = bytes.size();
        {
          internal::ScopedCpuTimer timer(&internal::Counters().hash_ns);
          w.sha256 = Sha256Hex(bytes);
        }
        WriteBytesAtomic(f.path, {bytes});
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
