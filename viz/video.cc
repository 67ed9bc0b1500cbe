#include "viz/video.h"

#include <opencv2/videoio.hpp>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "viz/internal/cv_image.h"

namespace ferry::viz {

struct VideoFile::Impl {
  AtomicOutputPath output;
  cv::VideoWriter writer;
  std::string codec;
  int width, height, frames = 0;

  Impl(const std::filesystem::path& path, int w, int h) : output(path), width(w), height(h) {}

  bool open(const std::string& fourcc, double fps) {
    if (fourcc.size() != 4) return false;
    writer.open(output.temporary().string(), cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), fps,
                cv::Size(width, height), true);
    if (writer.isOpened()) codec = fourcc;
    return writer.isOpened();
  }
};

VideoFile::VideoFile(const std::filesystem::path& path, int width, int height, double fps, const std::string& codec) {
  require_input(fps > 0 && fps <= 240, path.string() + ": fps must be in (0, 240] (got " + full_precision(fps) + ")");
  require_input(codec.size() == 4, path.string() + ": codec must be a four-character code (got '" + codec + "')");
  impl_ = std::make_unique<Impl>(path, width, height);
  const bool opened = impl_->open(codec, fps) || (codec == "avc1" && impl_->open("mp4v", fps));
  require_input(opened, path.string() + ": no video encoder for codec '" + codec + "' in this OpenCV build");
}

VideoFile::~VideoFile() = default;

void VideoFile::add(const Image& frame) {
  FERRY_CHECK(frame.width == impl_->width && frame.height == impl_->height);
  impl_->writer.write(internal::to_bgr(frame));
  ++impl_->frames;
}

void VideoFile::finish() {
  impl_->writer.release();
  impl_->output.commit();
}

const std::string& VideoFile::codec() const { return impl_->codec; }
int VideoFile::frames() const { return impl_->frames; }

}  // namespace ferry::viz
