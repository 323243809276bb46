#include "pipeline/viz/png.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rs::viz {
namespace {

TEST(Png, GrayAndRgbRoundTrip) {
  PngImage gray{5, 7, 1, {}};
  for (int i = 0; i < 35; ++i) gray.pixels.push_back(static_cast<unsigned char>(i * 7));
  const std::string bytes = EncodePng(gray);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const PngImage back = DecodePng(bytes, "gray");
  EXPECT_EQ(back.rows, 5);
  EXPECT_EQ(back.cols, 7);
  EXPECT_EQ(back.channels, 1);
  EXPECT_EQ(back.pixels, gray.pixels);

  PngImage rgb{2, 3, 3, {}};
  for (int i = 0; i < 18; ++i) rgb.pixels.push_back(static_cast<unsigned char>(255 - i * 11));
  const PngImage rgb_back = DecodePng(EncodePng(rgb), "rgb");
  EXPECT_EQ(rgb_back.channels, 3);
  EXPECT_EQ(rgb_back.pixels, rgb.pixels);
}

// A 3x4 RGB PNG written by another encoder (Python zlib), rows filtered with Sub, Up,
// Average and Paeth (PNG spec 9.2).
TEST(Png, DecodesEveryFilterType) {
  const std::string bytes(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x03\x00\x00"
      "\x00\x04\x08\x02\x00\x00\x00\xc4\x4f\x12\x50\x00\x00\x00\x25\x49\x44\x41\x54\x78\x9c\x63"
      "\x64\x60\x60\x15\x71\xe3\x02\x22\x26\x23\xb9\x28\x08\x62\xf6\xd6\xed\x52\x36\x32\x02\x22"
      "\x16\x20\x4f\x44\x8e\x0b\x88\x00\x74\x23\x06\x08\xb7\xc2\xc9\x94\x00\x00\x00\x00\x49\x45"
      "\x4e\x44\xae\x42\x60\x82",
      94);
  const PngImage image = DecodePng(bytes, "filters.png");
  ASSERT_EQ(image.rows, 4);
  ASSERT_EQ(image.cols, 3);
  const std::vector<unsigned char> expected = {
      0,   0,  5,   20,  70,  15,  40,  140, 25,  50,  30, 95, 70,  100, 105, 90,  170, 115,
      100, 60, 185, 120, 130, 195, 140, 200, 205, 150, 90, 19, 170, 160, 29,  190, 230, 39};
  EXPECT_EQ(image.pixels, expected);
  // Corrupt or unsupported files are errors naming the origin.
  EXPECT_THROW(DecodePng(bytes.substr(0, 50), "cut.png"), std::runtime_error);
  std::string sixteen_bit = bytes;
  sixteen_bit[24] = 16;
  try {
    DecodePng(sixteen_bit, "deep.png");
    ADD_FAILURE() << "16-bit PNG accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("deep.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodePng("GIF89a", "x.gif"), std::runtime_error);
  EXPECT_THROW(EncodePng(PngImage{2, 2, 4, std::vector<unsigned char>(16)}), std::invalid_argument);
}

}  // namespace
}  // namespace rs::viz
