#include "pipeline/viz/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "pipeline/io/atomic_file.h"
#include "pipeline/viz/png.h"

namespace rs::viz {
namespace {

cv::Scalar Bgr(const Color& c) { return cv::Scalar(c[2], c[1], c[0]); }

const cv::Scalar kBlack(0, 0, 0), kGray(200, 200, 200), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Writes an 8-bit gray or BGR image as PNG (pipeline/viz/png.h), atomically.
void WritePng(const std::string& path, const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("PNG: only 8-bit gray or BGR images: " + path);
  }
  cv::Mat samples;
  if (image.channels() == 3) {
    cv::cvtColor(image, samples, cv::COLOR_BGR2RGB);
  } else {
    samples = image.isContinuous() ? image : image.clone();
  }
  PngImage png{samples.rows, samples.cols, samples.channels(),
               std::vector<unsigned char>(samples.datastart, samples.dataend)};
  const std::string bytes = EncodePng(png);
  WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      },
      true);
}

// Reads a PNG as a BGR image, as cv::imread(path, IMREAD_COLOR) would.
cv::Mat ReadPngBgr(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read image " + path);
  std::stringstream bytes;
  bytes << in.rdbuf();
  PngImage png = DecodePng(bytes.str(), path);
  cv::Mat m(png.rows, png.cols, png.channels == 1 ? CV_8UC1 : CV_8UC3, png.pixels.data());
  cv::Mat bgr;
  cv::cvtColor(m, bgr, png.channels == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_RGB2BGR);
  return bgr;
}

// "Nice" tick step for a range, 1/2/5 x 10^k.
double TickStep(double range, int target_ticks) {
  const double raw = range / std::max(1, target_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

std::string FormatTick(double v, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, std::abs(v) < 1e-12 ? 0.0 : v);
  return buffer;
}

void PutTextCentered(cv::Mat& img, const std::string& text, cv::Point center, double scale,
                     int thickness = 1) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  cv::putText(img, text, center - cv::Point(size.width / 2, -size.height / 2), kFont, scale, kBlack,
              thickness, cv::LINE_AA);
}

// Viridis-like color map from 5 anchor colors, t in [0, 1].
cv::Vec3b ColorMap(double t) {
  static const double kAnchors[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    const double v = kAnchors[i][c] * (1 - f) + kAnchors[i + 1][c] * f;
    out[2 - c] = static_cast<unsigned char>(std::lround(v));  // BGR.
  }
  return out;
}

}  // namespace

Color Palette(int i) {
  static const Color kColors[10] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return kColors[((i % 10) + 10) % 10];
}

Figure::Figure(int width_px, int height_px, std::string title, std::string x_label,
               std::string y_label)
    : width_px_(width_px),
      height_px_(height_px),
      title_(std::move(title)),
      x_label_(std::move(x_label)),
      y_label_(std::move(y_label)) {}

void Figure::Add(Series series) { series_.push_back(std::move(series)); }

void Figure::AddSegments(const std::vector<std::array<double, 4>>& segments, Color color,
                         double width_px, std::string label) {
  segment_sets_.push_back({segments, color, width_px, std::move(label)});
}

void Figure::SetXRange(double lo, double hi) {
  fixed_x_ = true;
  x_lo_ = lo;
  x_hi_ = hi;
}

void Figure::SetYRange(double lo, double hi) {
  fixed_y_ = true;
  y_lo_ = lo;
  y_hi_ = hi;
}

namespace {

using SegmentSets = std::vector<Figure::SegmentSet>;

// The data bounds [x_lo, x_hi] x [y_lo, y_hi] of a figure.
struct Range {
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
};

// Bounds of every finite point, error bar end and segment end, with a margin (3 % in x,
// 5 % in y); a unit box without data, a unit span for a flat axis.
Range DataRange(const std::vector<Series>& series, const SegmentSets& sets) {
  double xl = std::numeric_limits<double>::infinity(), xh = -xl, yl = xl, yh = -xl;
  auto grow = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    xl = std::min(xl, x), xh = std::max(xh, x), yl = std::min(yl, y), yh = std::max(yh, y);
  };
  for (const Series& s : series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double e = i < s.y_err.size() ? s.y_err[i] : 0.0;
      grow(s.x[i], s.y[i] - e);
      grow(s.x[i], s.y[i] + e);
    }
  }
  for (const Figure::SegmentSet& set : sets) {
    for (const auto& seg : set.segments) {
      grow(seg[0], seg[1]);
      grow(seg[2], seg[3]);
    }
  }
  if (!std::isfinite(xl)) xl = 0, xh = 1, yl = 0, yh = 1;
  if (xh - xl < 1e-9) xl -= 0.5, xh += 0.5;
  if (yh - yl < 1e-9) yl -= 0.5, yh += 0.5;
  const double mx = 0.03 * (xh - xl), my = 0.05 * (yh - yl);
  return {xl - mx, xh + mx, yl - my, yh + my};
}

// Width of the legend right of the frame (0 without labels).
int LegendWidth(const std::vector<Series>& series, const SegmentSets& sets) {
  int legend_w = 0;
  auto widen = [&](const std::string& label) {
    if (label.empty()) return;
    int baseline = 0;
    legend_w = std::max(legend_w, 40 + cv::getTextSize(label, kFont, 0.45, 1, &baseline).width);
  };
  for (const Figure::SegmentSet& set : sets) widen(set.label);
  for (const Series& s : series) widen(s.label);
  return legend_w;
}

// The plot rectangle in pixels and the data range it shows.
struct Frame {
  static constexpr int kShift = 4;  // Sub-pixel drawing.
  Range range;
  int left = 80, top = 50, pw = 0, ph = 0;

  cv::Point2d ToPx(double x, double y) const {
    return cv::Point2d(left + (x - range.x_lo) / (range.x_hi - range.x_lo) * pw,
                       top + (range.y_hi - y) / (range.y_hi - range.y_lo) * ph);
  }
  // A point of the plot rectangle's sub-image, in fixed point (kShift bits).
  cv::Point InPlot(double x, double y) const {
    const cv::Point2d p = ToPx(x, y);
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift)))) -
           cv::Point(left << kShift, top << kShift);
  }
};

// The frame of a width x height image with a legend `legend_w` wide; with equal_aspect the
// tighter axis grows so that one unit is the same number of pixels on both.
Frame MakeFrame(int width_px, int height_px, int legend_w, Range range, bool equal_aspect) {
  Frame f;
  const int right = 20 + legend_w, bottom = 60;
  f.pw = width_px - f.left - right;
  f.ph = height_px - f.top - bottom;
  if (equal_aspect) {
    const double sx = (range.x_hi - range.x_lo) / f.pw, sy = (range.y_hi - range.y_lo) / f.ph;
    if (sx > sy) {
      const double c = 0.5 * (range.y_lo + range.y_hi), h = 0.5 * sx * f.ph;
      range.y_lo = c - h, range.y_hi = c + h;
    } else {
      const double c = 0.5 * (range.x_lo + range.x_hi), h = 0.5 * sy * f.pw;
      range.x_lo = c - h, range.x_hi = c + h;
    }
  }
  f.range = range;
  return f;
}

// Grid lines at "nice" ticks, tick labels and the frame.
void DrawGrid(cv::Mat& img, const Frame& f) {
  const Range& r = f.range;
  const double xs = TickStep(r.x_hi - r.x_lo, 8), ys = TickStep(r.y_hi - r.y_lo, 6);
  for (double x = std::ceil(r.x_lo / xs) * xs; x <= r.x_hi + 1e-9; x += xs) {
    const cv::Point2d p = f.ToPx(x, r.y_lo);
    cv::line(img, cv::Point(p.x, f.top), cv::Point(p.x, f.top + f.ph), kGray, 1);
    PutTextCentered(img, FormatTick(x, xs), cv::Point(p.x, f.top + f.ph + 15), 0.4);
  }
  for (double y = std::ceil(r.y_lo / ys) * ys; y <= r.y_hi + 1e-9; y += ys) {
    const cv::Point2d p = f.ToPx(r.x_lo, y);
    cv::line(img, cv::Point(f.left, p.y), cv::Point(f.left + f.pw, p.y), kGray, 1);
    const std::string t = FormatTick(y, ys);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(t, kFont, 0.4, 1, &baseline);
    cv::putText(img, t, cv::Point(f.left - 6 - size.width, p.y + size.height / 2), kFont, 0.4,
                kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(img, cv::Rect(f.left, f.top, f.pw, f.ph), kBlack, 1);
}

// Segments, then series, clipped to the plot rectangle `plot`.
void DrawData(cv::Mat& plot, const Frame& f, const std::vector<Series>& series,
              const SegmentSets& sets) {
  constexpr int kShift = Frame::kShift;
  for (const Figure::SegmentSet& set : sets) {
    for (const auto& seg : set.segments) {
      cv::line(plot, f.InPlot(seg[0], seg[1]), f.InPlot(seg[2], seg[3]), Bgr(set.color),
               std::max(1, static_cast<int>(set.width_px)), cv::LINE_AA, kShift);
    }
  }
  for (const Series& s : series) {
    const int w = std::max(1, static_cast<int>(std::lround(s.width_px)));
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      const cv::Point p = f.InPlot(s.x[i], s.y[i]);
      switch (s.style) {
        case Series::Style::kLine:
          if (i > 0) {
            cv::line(plot, f.InPlot(s.x[i - 1], s.y[i - 1]), p, Bgr(s.color), w, cv::LINE_AA,
                     kShift);
          }
          break;
        case Series::Style::kPoints:
          cv::circle(plot, p, w << kShift, Bgr(s.color), cv::FILLED, cv::LINE_AA, kShift);
          break;
        case Series::Style::kErrorBars: {
          const double e = i < s.y_err.size() ? s.y_err[i] : 0.0;
          cv::line(plot, f.InPlot(s.x[i], s.y[i] - e), f.InPlot(s.x[i], s.y[i] + e), Bgr(s.color),
                   1, cv::LINE_AA, kShift);
          cv::circle(plot, p, (w + 1) << kShift, Bgr(s.color), cv::FILLED, cv::LINE_AA, kShift);
          break;
        }
      }
    }
  }
}

// Title above, x label below, y label rotated left of the frame.
void DrawLabels(cv::Mat& img, const Frame& f, const std::string& title, const std::string& x_label,
                const std::string& y_label) {
  PutTextCentered(img, title, cv::Point(img.cols / 2, 22), 0.6, 1);
  PutTextCentered(img, x_label, cv::Point(f.left + f.pw / 2, img.rows - 18), 0.5);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(y_label, kFont, 0.5, 1, &baseline);
  cv::Mat label(size.height + 8, size.width + 4, CV_8UC3, kWhite);
  cv::putText(label, y_label, cv::Point(2, size.height + 2), kFont, 0.5, kBlack, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y0 = std::max(0, f.top + f.ph / 2 - rotated.rows / 2);
  if (y0 + rotated.rows <= img.rows && rotated.cols + 4 <= f.left) {
    rotated.copyTo(img(cv::Rect(4, y0, rotated.cols, rotated.rows)));
  }
}

// One legend line per labelled segment set, then per labelled series, right of the frame.
void DrawLegend(cv::Mat& img, const Frame& f, const std::vector<Series>& series,
                const SegmentSets& sets) {
  int ly = f.top + 16;
  const int x = f.left + f.pw;
  auto legend = [&](const std::string& label, const Color& color) {
    if (label.empty()) return;
    cv::line(img, cv::Point(x + 12, ly - 4), cv::Point(x + 37, ly - 4), Bgr(color), 3, cv::LINE_AA);
    cv::putText(img, label, cv::Point(x + 44, ly), kFont, 0.45, kBlack, 1, cv::LINE_AA);
    ly += 18;
  };
  for (const Figure::SegmentSet& set : sets) legend(set.label, set.color);
  for (const Series& s : series) legend(s.label, s.color);
}

}  // namespace

void Figure::SavePng(const std::string& path) const {
  Range range = DataRange(series_, segment_sets_);
  if (fixed_x_) range.x_lo = x_lo_, range.x_hi = x_hi_;
  if (fixed_y_) range.y_lo = y_lo_, range.y_hi = y_hi_;
  // The legend sits right of the frame, never over the data.
  const Frame f =
      MakeFrame(width_px_, height_px_, LegendWidth(series_, segment_sets_), range, equal_aspect_);
  cv::Mat img(height_px_, width_px_, CV_8UC3, kWhite);
  DrawGrid(img, f);
  cv::Mat plot = img(cv::Rect(f.left, f.top, f.pw, f.ph));
  DrawData(plot, f, series_, segment_sets_);
  DrawLabels(img, f, title_, x_label_, y_label_);
  DrawLegend(img, f, series_, segment_sets_);
  WritePng(path, img);
}

void SaveHeatmapPng(const std::string& path, const Heatmap& h, const std::string& title,
                    const std::string& unit, const std::vector<Eigen::Vector2d>& overlay_points) {
  if (h.rows <= 0 || h.cols <= 0 || h.values.size() != static_cast<size_t>(h.rows * h.cols)) {
    throw std::invalid_argument("heatmap: values do not match rows x cols");
  }
  const auto [lo, hi] = HeatmapRange(h);
  // Scale so the longer side is about 700 px; axes in metres (world frame) left and below,
  // the colour bar right with its unit above it.
  const int scale = std::max(1, 700 / std::max(h.rows, h.cols));
  const int gw = h.cols * scale, gh = h.rows * scale;
  const int top = 50, left = 60, bottom = 50, bar = 110;
  cv::Mat img(gh + top + bottom, gw + left + bar, CV_8UC3, kWhite);
  for (int r = 0; r < h.rows; ++r) {
    for (int c = 0; c < h.cols; ++c) {
      const double v = h.values[r * h.cols + c];
      const cv::Vec3b color =
          std::isfinite(v) ? ColorMap((v - lo) / (hi - lo)) : cv::Vec3b(230, 230, 230);
      // Row 0 is the bottom of the picture.
      cv::rectangle(img, cv::Rect(left + c * scale, top + (h.rows - 1 - r) * scale, scale, scale),
                    cv::Scalar(color[0], color[1], color[2]), cv::FILLED);
    }
  }
  for (const Eigen::Vector2d& p : overlay_points) {
    const double c = (p.x() - h.origin_x_m) / h.cell_m, r = (p.y() - h.origin_y_m) / h.cell_m;
    cv::circle(img, cv::Point(left + c * scale, top + (h.rows - r) * scale), 2, kWhite, cv::FILLED);
  }
  cv::rectangle(img, cv::Rect(left, top, gw, gh), kBlack, 1);
  const double w_m = h.cols * h.cell_m, h_m = h.rows * h.cell_m;
  const double xs = TickStep(w_m, 8), ys = TickStep(h_m, 8);
  for (double x = std::ceil(h.origin_x_m / xs) * xs; x <= h.origin_x_m + w_m + 1e-9; x += xs) {
    const int px = left + static_cast<int>(std::lround((x - h.origin_x_m) / h.cell_m * scale));
    cv::line(img, cv::Point(px, top + gh), cv::Point(px, top + gh + 4), kBlack, 1);
    PutTextCentered(img, FormatTick(x, xs), cv::Point(px, top + gh + 14), 0.4);
  }
  for (double y = std::ceil(h.origin_y_m / ys) * ys; y <= h.origin_y_m + h_m + 1e-9; y += ys) {
    const int py = top + gh - static_cast<int>(std::lround((y - h.origin_y_m) / h.cell_m * scale));
    cv::line(img, cv::Point(left - 4, py), cv::Point(left, py), kBlack, 1);
    const std::string t = FormatTick(y, ys);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(t, kFont, 0.4, 1, &baseline);
    cv::putText(img, t, cv::Point(left - 6 - size.width, py + size.height / 2), kFont, 0.4, kBlack,
                1, cv::LINE_AA);
  }
  PutTextCentered(img, "x (m)", cv::Point(left + gw / 2, top + gh + 34), 0.45);
  cv::putText(img, "y (m)", cv::Point(4, top - 8), kFont, 0.45, kBlack, 1, cv::LINE_AA);
  for (int y = 0; y < gh; ++y) {
    const cv::Vec3b color = ColorMap(1.0 - static_cast<double>(y) / std::max(1, gh - 1));
    cv::line(img, cv::Point(left + gw + 15, top + y), cv::Point(left + gw + 30, top + y),
             cv::Scalar(color[0], color[1], color[2]));
  }
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.0f", hi);
  cv::putText(img, buffer, cv::Point(left + gw + 35, top + 10), kFont, 0.4, kBlack, 1, cv::LINE_AA);
  std::snprintf(buffer, sizeof(buffer), "%.0f", lo);
  cv::putText(img, buffer, cv::Point(left + gw + 35, top + gh), kFont, 0.4, kBlack, 1, cv::LINE_AA);
  cv::putText(img, unit, cv::Point(left + gw + 12, top - 8), kFont, 0.45, kBlack, 1, cv::LINE_AA);
  PutTextCentered(img, title, cv::Point(img.cols / 2, 18), 0.55);
  std::snprintf(buffer, sizeof(buffer), "cell %.2f m", h.cell_m);
  cv::putText(img, buffer, cv::Point(left + gw - 90, top + gh + 34), kFont, 0.4, kBlack, 1,
              cv::LINE_AA);
  WritePng(path, img);
}

std::pair<double, double> HeatmapRange(const Heatmap& h) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : h.values) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1e-9) hi = lo + 1;
  return {lo, hi};
}

Heatmap ResampleHeatmap(const Heatmap& from, const Heatmap& to) {
  Heatmap out = to;
  out.values.assign(static_cast<size_t>(std::max(0, to.rows)) * std::max(0, to.cols),
                    std::numeric_limits<double>::quiet_NaN());
  auto at = [&](int c, int r) {
    if (c < 0 || r < 0 || c >= from.cols || r >= from.rows) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return from.values[static_cast<size_t>(r) * from.cols + c];
  };
  for (int r = 0; r < to.rows; ++r) {
    for (int c = 0; c < to.cols; ++c) {
      // The target cell's centre in `from`'s cell units.
      const double u = (to.origin_x_m + (c + 0.5) * to.cell_m - from.origin_x_m) / from.cell_m;
      const double v = (to.origin_y_m + (r + 0.5) * to.cell_m - from.origin_y_m) / from.cell_m;
      if (!std::isfinite(at(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v))))) {
        continue;
      }
      const int c0 = static_cast<int>(std::floor(u - 0.5)),
                r0 = static_cast<int>(std::floor(v - 0.5));
      const double fu = u - 0.5 - c0, fv = v - 0.5 - r0;
      double sum_w = 0.0, sum_wv = 0.0;
      for (int dr = 0; dr <= 1; ++dr) {
        for (int dc = 0; dc <= 1; ++dc) {
          const double value = at(c0 + dc, r0 + dr);
          const double w = (dc ? fu : 1.0 - fu) * (dr ? fv : 1.0 - fv);
          if (!std::isfinite(value) || w <= 0.0) continue;
          sum_w += w;
          sum_wv += w * value;
        }
      }
      if (sum_w > 0.0) out.values[static_cast<size_t>(r) * to.cols + c] = sum_wv / sum_w;
    }
  }
  return out;
}

void SaveHeatmapGrid(const std::string& pgm_path, const std::string& yaml_path, const Heatmap& h,
                     const std::string& yaml_comment) {
  if (h.rows <= 0 || h.cols <= 0 || h.values.size() != static_cast<size_t>(h.rows * h.cols)) {
    throw std::invalid_argument("heatmap: values do not match rows x cols");
  }
  const auto [lo, hi] = HeatmapRange(h);
  std::string pgm = "P5\n" + std::to_string(h.cols) + " " + std::to_string(h.rows) + "\n255\n";
  for (int r = h.rows - 1; r >= 0; --r) {  // PGM row 0 is the top, heatmap row 0 the bottom.
    for (int c = 0; c < h.cols; ++c) {
      const double v = h.values[static_cast<size_t>(r) * h.cols + c];
      pgm.push_back(static_cast<char>(
          std::isfinite(v) ? 1 + static_cast<int>(std::lround(254.0 * (v - lo) / (hi - lo))) : 0));
    }
  }
  WriteFileAtomically(
      pgm_path, [&](std::ostream& out) { out << pgm; }, true);
  char yaml[1024];
  std::snprintf(yaml, sizeof(yaml),
                "# %s\n# Pixel p in 1..255 is value_min + (p - 1) * (value_max - value_min) / 254;"
                " 0 = no data.\nschema: radioslam.heatmap_grid\nschema_version: 1\nimage: "
                "%s\nmode: raw\nresolution: %.6f\norigin: [%.6f, %.6f, "
                "0.000000]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nvalue_min: %.3f\n"
                "value_max: %.3f\n",
                yaml_comment.c_str(), std::filesystem::path(pgm_path).filename().string().c_str(),
                h.cell_m, h.origin_x_m, h.origin_y_m, lo, hi);
  WriteTextAtomically(yaml_path, yaml);
}

void SaveGrayPng(const std::string& path, int rows, int cols,
                 const std::vector<unsigned char>& pixels) {
  if (pixels.size() != static_cast<size_t>(rows) * cols) {
    throw std::invalid_argument("gray image: pixel count does not match rows x cols");
  }
  cv::Mat img(rows, cols, CV_8UC1, const_cast<unsigned char*>(pixels.data()));
  WritePng(path, img);
}

void SaveSideBySide(const std::string& path, const std::vector<std::string>& pngs,
                    const std::vector<std::string>& captions) {
  std::vector<cv::Mat> images;
  int height = 0, width = 0;
  for (const std::string& p : pngs) {
    images.push_back(ReadPngBgr(CurrentPath(p)));  // Maybe written by this stage.
  }
  // Scale all to the same height (at most 800 px).
  for (const cv::Mat& m : images) height = std::max(height, m.rows);
  height = std::min(height, 800);
  for (cv::Mat& m : images) {
    const double s = static_cast<double>(height) / m.rows;
    cv::resize(m, m, cv::Size(std::max(1, static_cast<int>(m.cols * s)), height), 0, 0,
               s < 1 ? cv::INTER_AREA : cv::INTER_NEAREST);
    width += m.cols + 10;
  }
  const int top = 36;
  cv::Mat out(height + top, std::max(10, width), CV_8UC3, kWhite);
  int x = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    images[i].copyTo(out(cv::Rect(x, top, images[i].cols, images[i].rows)));
    if (i < captions.size())
      PutTextCentered(out, captions[i], cv::Point(x + images[i].cols / 2, 18), 0.6);
    x += images[i].cols + 10;
  }
  WritePng(path, out);
}

}  // namespace rs::viz
