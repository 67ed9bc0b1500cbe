#pragma once
// An MP4 (or AVI, MKV: by the extension) file written frame by frame through FFmpeg, atomically: the
// video appears under its name only when finish() succeeds. H.264 ("avc1") is encoded by libx264 with
// its "ultrafast" preset at constant quality (CRF 20); other codecs at a fixed quantiser.
#include <filesystem>
#include <memory>
#include <string>

#include "viz/image.h"

namespace ferry::viz {

class VideoFile {
 public:
  /// Opens an encoder for `codec` (a FourCC such as "avc1", "mp4v", "MJPG"); "avc1" falls back to
  /// "mp4v" when FFmpeg has no H.264 encoder. Throws ferry::InputError naming the path when the
  /// folder is missing, fps is not in (0, 240], the size is odd or no encoder opens.
  VideoFile(const std::filesystem::path& path, int width, int height, double fps, const std::string& codec);
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  /// Appends a frame; it must have the size given at construction.
  void add(const Image& frame);
  /// Closes the encoder and renames the file into place.
  void finish();
  /// The FourCC actually used.
  const std::string& codec() const;
  /// FFmpeg's name of the encoder (e.g. "libx264", "mpeg4").
  const std::string& encoder() const;
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ferry::viz
