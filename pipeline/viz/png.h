// PNG files of 8-bit gray or RGB images, with zlib only: the stages that write images then
// load OpenCV's core and imgproc (drawing), not imgcodecs, whose Debian build pulls in GDAL
// and its dependencies at every start of a stage (see "Fixed cost per run" in
// docs/results.md for the shared libraries each stage loads).
#pragma once

#include <string>
#include <vector>

namespace rs::viz {

struct PngImage {
  int rows = 0;
  int cols = 0;
  int channels = 1;                   // 1 gray, 3 RGB.
  std::vector<unsigned char> pixels;  // Row-major, channels interleaved.
};

// The PNG file bytes of `image` (non-interlaced, 8 bits per sample, deflate level 6).
// Throws std::invalid_argument for a size or channel count PNG cannot hold.
std::string EncodePng(const PngImage& image);

// Decodes an 8-bit gray or RGB, non-interlaced PNG (every filter type; what EncodePng writes).
// Throws std::runtime_error naming `origin` for anything else or corrupt data.
PngImage DecodePng(const std::string& bytes, const std::string& origin);

}  // namespace rs::viz
