#include "pipeline/viz/png.h"

#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace rs::viz {
namespace {

constexpr char kSignature[] = "\x89PNG\r\n\x1a\n";

void PutU32(std::string* out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out->push_back(static_cast<char>((v >> shift) & 0xff));
}

uint32_t GetU32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

// One chunk: length, type, data, CRC-32 of type and data (PNG spec, section 5.3).
void PutChunk(std::string* out, const char* type, const std::string& data) {
  PutU32(out, static_cast<uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out->append(body);
  PutU32(out, static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(body.data()),
                                          static_cast<uInt>(body.size()))));
}

// Paeth predictor (PNG spec, section 9.4).
int Paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

}  // namespace

std::string EncodePng(const PngImage& image) {
  if (image.rows <= 0 || image.cols <= 0 || (image.channels != 1 && image.channels != 3) ||
      image.pixels.size() != static_cast<size_t>(image.rows) * image.cols * image.channels) {
    throw std::invalid_argument("PNG: image size or channel count not supported");
  }
  const size_t stride = static_cast<size_t>(image.cols) * image.channels;
  std::string raw;  // Filter type 0 (none) before every row.
  raw.reserve((stride + 1) * image.rows);
  for (int r = 0; r < image.rows; ++r) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(image.pixels.data()) + r * stride, stride);
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string deflated(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(deflated.data()), &size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                6) != Z_OK) {
    throw std::runtime_error("PNG: deflate failed");
  }
  deflated.resize(size);
  std::string ihdr;
  PutU32(&ihdr, static_cast<uint32_t>(image.cols));
  PutU32(&ihdr, static_cast<uint32_t>(image.rows));
  ihdr += std::string{8, static_cast<char>(image.channels == 1 ? 0 : 2), 0, 0, 0};
  std::string out(kSignature, 8);
  PutChunk(&out, "IHDR", ihdr);
  PutChunk(&out, "IDAT", deflated);
  PutChunk(&out, "IEND", "");
  return out;
}

PngImage DecodePng(const std::string& bytes, const std::string& origin) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(origin + ": PNG: " + what); };
  if (bytes.size() < 8 || bytes.compare(0, 8, kSignature, 8) != 0) fail("no PNG signature");
  PngImage image;
  std::string idat;
  bool have_header = false;
  for (size_t at = 8;;) {
    if (at + 12 > bytes.size()) fail("truncated chunk");
    const uint32_t length = GetU32(bytes, at);
    if (length > bytes.size() - at - 12) fail("chunk length past the end");
    const std::string type = bytes.substr(at + 4, 4);
    const std::string data = bytes.substr(at + 8, length);
    at += 12 + static_cast<size_t>(length);
    if (type == "IHDR") {
      if (length != 13) fail("IHDR length");
      image.cols = static_cast<int>(GetU32(data, 0));
      image.rows = static_cast<int>(GetU32(data, 4));
      const int depth = static_cast<unsigned char>(data[8]), color = data[9];
      if (depth != 8 || (color != 0 && color != 2) || data[12] != 0) {
        fail("only 8-bit gray or RGB, non-interlaced images are supported");
      }
      if (image.rows <= 0 || image.cols <= 0 || image.rows > 1 << 15 || image.cols > 1 << 15) {
        fail("image size");
      }
      image.channels = color == 0 ? 1 : 3;
      have_header = true;
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      break;
    }
  }
  if (!have_header) fail("no IHDR");
  const size_t stride = static_cast<size_t>(image.cols) * image.channels;
  std::string raw((stride + 1) * image.rows, '\0');
  uLongf size = static_cast<uLongf>(raw.size());
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &size,
                 reinterpret_cast<const Bytef*>(idat.data()),
                 static_cast<uLong>(idat.size())) != Z_OK ||
      size != raw.size()) {
    fail("corrupt image data");
  }
  // Undo the per-row filters (PNG spec, section 9.2).
  image.pixels.assign(stride * image.rows, 0);
  const int bpp = image.channels;
  for (int r = 0; r < image.rows; ++r) {
    const int filter = static_cast<unsigned char>(raw[r * (stride + 1)]);
    const unsigned char* in =
        reinterpret_cast<const unsigned char*>(raw.data()) + r * (stride + 1) + 1;
    unsigned char* row = image.pixels.data() + r * stride;
    const unsigned char* up = r > 0 ? row - stride : nullptr;
    for (size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<size_t>(bpp) ? row[i - bpp] : 0;
      const int b = up ? up[i] : 0;
      const int c = up && i >= static_cast<size_t>(bpp) ? up[i - bpp] : 0;
      int predicted = 0;
      switch (filter) {
        case 0:
          break;
        case 1:
          predicted = a;
          break;
        case 2:
          predicted = b;
          break;
        case 3:
          predicted = (a + b) / 2;
          break;
        case 4:
          predicted = Paeth(a, b, c);
          break;
        default:
          fail("unknown filter type " + std::to_string(filter));
      }
      row[i] = static_cast<unsigned char>(in[i] + predicted);
    }
  }
  return image;
}

}  // namespace rs::viz
