#include "draftlab/report/plot.hpp"

#include <QBuffer>
#include <QFontMetricsF>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>
#include <QSvgGenerator>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace draftlab::report {

Rgb palette(std::size_t index) {
  static constexpr std::array<Rgb, 8> kOkabeIto = {{{230, 159, 0},
                                                    {86, 180, 233},
                                                    {0, 158, 115},
                                                    {0, 114, 178},
                                                    {213, 94, 0},
                                                    {204, 121, 167},
                                                    {240, 228, 66},
                                                    {0, 0, 0}}};
  return kOkabeIto[index % kOkabeIto.size()];
}

Series line_series(std::string label, std::vector<double> x, std::vector<double> y, Rgb colour,
                   Stroke stroke) {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.colour = colour;
  s.marker = Marker::none;
  s.line = stroke;
  return s;
}

Series curve_series(std::string label, const std::function<double(double)>& f, double x0, double x1,
                    Rgb colour, Stroke stroke, int n) {
  if (n < 2) throw std::invalid_argument("curve_series: need at least 2 samples");
  std::vector<double> x(static_cast<std::size_t>(n)), y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = x0 + (x1 - x0) * static_cast<double>(i) / static_cast<double>(n - 1);
    y[i] = f(x[i]);
  }
  return line_series(std::move(label), std::move(x), std::move(y), colour, stroke);
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) throw std::invalid_argument("nice_ticks: range not finite");
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    const double pad = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * power;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  // Snap to whole steps with a tolerance so 0.30000000004 does not add a tick.
  const double eps = step * 1e-9;
  const double first = std::floor((lo + eps) / step) * step;
  const double last = std::ceil((hi - eps) / step) * step;
  std::vector<double> ticks;
  for (double t = first; t <= last + eps; t += step) ticks.push_back(std::abs(t) < eps ? 0.0 : t);
  return ticks;
}

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

void check_lengths(const std::string& what, const std::string& label, std::size_t a, std::size_t b) {
  if (a != b)
    throw std::invalid_argument("plot: " + what + " '" + label + "' has " + std::to_string(a) +
                                " x values but " + std::to_string(b) + " y values");
}

// The axis's shown range and ticks: the data's extent widened to whole ticks, unless set.
struct Scale {
  double lo = 0.0, hi = 1.0;
  std::vector<double> ticks;
  int decimals = 0;
};

int tick_decimals(const std::vector<double>& ticks) {
  // Enough decimals that neighbouring ticks print differently (0.25 needs two).
  for (int d = 0; d <= 6; ++d) {
    bool distinct = true;
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      const double scaled = ticks[i] * std::pow(10.0, d);
      if (std::abs(scaled - std::round(scaled)) > 1e-6 * std::max(1.0, std::abs(scaled))) distinct = false;
    }
    if (distinct) return d;
  }
  return 6;
}

Scale make_scale(const Axis& axis, Range data) {
  if (data.empty()) data = {0.0, 1.0};
  if (data.hi == data.lo) {
    const double pad = data.lo == 0.0 ? 1.0 : std::abs(data.lo) * 0.1;
    data = {data.lo - pad, data.hi + pad};
  }
  // An unset end lies a little beyond the data, so markers at the extremes are not cut by the frame.
  const double margin = 0.04 * (data.hi - data.lo);
  Scale s;
  s.lo = axis.min ? *axis.min : data.lo - margin;
  s.hi = axis.max ? *axis.max : data.hi + margin;
  s.ticks = axis.ticks.empty() ? nice_ticks(s.lo, s.hi) : axis.ticks;
  if (!(s.hi > s.lo) || !std::isfinite(s.lo) || !std::isfinite(s.hi))
    throw std::invalid_argument("plot: axis '" + axis.label + "' has an empty range");
  std::erase_if(s.ticks,
                [&](double t) { return t < s.lo - 1e-9 * (s.hi - s.lo) || t > s.hi + 1e-9 * (s.hi - s.lo); });
  s.decimals = tick_decimals(s.ticks);
  return s;
}

std::pair<Range, Range> data_ranges(const Plot& plot) {
  Range x, y;
  for (const auto& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        x.add(s.x[i]);
        y.add(s.y[i]);
        if (i < s.y_error.size() && std::isfinite(s.y_error[i])) {
          y.add(s.y[i] - s.y_error[i]);
          y.add(s.y[i] + s.y_error[i]);
        }
      }
  }
  for (const auto& b : plot.bands)
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      x.add(b.x[i]);
      y.add(b.low[i]);
      y.add(b.high[i]);
    }
  return {x, y};
}

QColor qcolour(Rgb c, double alpha = 1.0) {
  return QColor(c.r, c.g, c.b, static_cast<int>(std::lround(alpha * 255)));
}

Qt::PenStyle pen_style(Stroke s) {
  switch (s) {
    case Stroke::none:
      return Qt::NoPen;
    case Stroke::solid:
      return Qt::SolidLine;
    case Stroke::dashed:
      return Qt::DashLine;
    case Stroke::dotted:
      return Qt::DotLine;
  }
  return Qt::SolidLine;
}

void draw_marker(QPainter& p, Marker m, QPointF c, double size, Rgb colour, bool filled) {
  if (m == Marker::none) return;
  const double r = size / 2.0;
  p.setPen(QPen(qcolour(colour), 1.4));
  p.setBrush(filled ? QBrush(qcolour(colour)) : QBrush(Qt::white));
  switch (m) {
    case Marker::none:
      return;
    case Marker::circle:
      p.drawEllipse(c, r, r);
      return;
    case Marker::square:
      p.drawRect(QRectF(c.x() - r, c.y() - r, size, size));
      return;
    case Marker::triangle: {
      QPolygonF t;
      t << QPointF(c.x(), c.y() - r * 1.15) << QPointF(c.x() + r * 1.1, c.y() + r * 0.85)
        << QPointF(c.x() - r * 1.1, c.y() + r * 0.85);
      p.drawPolygon(t);
      return;
    }
    case Marker::diamond: {
      QPolygonF d;
      d << QPointF(c.x(), c.y() - r * 1.25) << QPointF(c.x() + r * 1.25, c.y())
        << QPointF(c.x(), c.y() + r * 1.25) << QPointF(c.x() - r * 1.25, c.y());
      p.drawPolygon(d);
      return;
    }
    case Marker::cross:
      p.setPen(QPen(qcolour(colour), 2.0));
      p.drawLine(QPointF(c.x() - r, c.y() - r), QPointF(c.x() + r, c.y() + r));
      p.drawLine(QPointF(c.x() - r, c.y() + r), QPointF(c.x() + r, c.y() - r));
      return;
  }
}

struct LegendEntry {
  QString text;
  const Series* series = nullptr;
  const Band* band = nullptr;
  const Reference* reference = nullptr;
};

std::vector<LegendEntry> legend_entries(const Plot& plot) {
  std::vector<LegendEntry> out;
  for (const auto& s : plot.series)
    if (!s.label.empty()) out.push_back({QString::fromStdString(s.label), &s, nullptr, nullptr});
  for (const auto& r : plot.references)
    if (!r.label.empty()) out.push_back({QString::fromStdString(r.label), nullptr, nullptr, &r});
  for (const auto& b : plot.bands)
    if (!b.label.empty()) out.push_back({QString::fromStdString(b.label), nullptr, &b, nullptr});
  return out;
}

constexpr double kSwatch = 26.0;  // legend sample width

QSizeF legend_size(const std::vector<LegendEntry>& entries, const QFontMetricsF& fm) {
  double w = 0.0;
  for (const auto& e : entries) w = std::max(w, fm.horizontalAdvance(e.text));
  return {w + kSwatch + 22.0, entries.size() * fm.height() * 1.25 + 10.0};
}

void draw_legend(QPainter& p, const std::vector<LegendEntry>& entries, QRectF box, const QFontMetricsF& fm) {
  p.setPen(QPen(QColor(160, 160, 160), 0.8));
  p.setBrush(QColor(255, 255, 255, 230));
  p.drawRect(box);
  const double row = fm.height() * 1.25;
  double y = box.top() + 5.0 + row / 2.0;
  for (const auto& e : entries) {
    const QPointF left(box.left() + 8.0, y), right(box.left() + 8.0 + kSwatch, y);
    if (e.band && e.band->opacity <= 0.0) {  // bounds only: show the outline
      p.setPen(QPen(qcolour(e.band->colour), 1.2, pen_style(e.band->edge)));
      p.drawLine(left, right);
    } else if (e.band) {
      p.setPen(Qt::NoPen);
      p.setBrush(qcolour(e.band->colour, std::max(e.band->opacity, 0.3)));
      p.drawRect(QRectF(left.x(), y - row * 0.3, kSwatch, row * 0.6));
    } else if (e.reference) {
      p.setPen(QPen(qcolour(e.reference->colour), 1.6, pen_style(e.reference->line)));
      p.drawLine(left, right);
    } else if (e.series) {
      if (e.series->line != Stroke::none) {
        p.setPen(QPen(qcolour(e.series->colour), e.series->line_width_px, pen_style(e.series->line)));
        p.drawLine(left, right);
      }
      draw_marker(p, e.series->marker, (left + right) / 2.0, e.series->marker_size_px, e.series->colour,
                  e.series->filled);
    }
    p.setPen(Qt::black);
    p.drawText(QRectF(right.x() + 6.0, y - row / 2.0, box.right() - right.x(), row),
               Qt::AlignVCenter | Qt::AlignLeft, e.text);
    y += row;
  }
}

}  // namespace

void check(const Plot& plot) {
  for (const auto& s : plot.series) {
    check_lengths("series", s.label, s.x.size(), s.y.size());
    if (!s.y_error.empty()) check_lengths("series error bars", s.label, s.x.size(), s.y_error.size());
  }
  for (const auto& b : plot.bands) {
    check_lengths("band", b.label, b.x.size(), b.low.size());
    check_lengths("band", b.label, b.x.size(), b.high.size());
  }
  const auto [xr, yr] = data_ranges(plot);
  make_scale(plot.x, xr);
  make_scale(plot.y, yr);
}

void paint(const Plot& plot, QPainter& p, const QRectF& area) {
  if (!qobject_cast<QGuiApplication*>(QCoreApplication::instance()))
    throw std::logic_error("draftlab::report: painting needs a QGuiApplication (construct a GuiSession)");
  check(plot);
  const auto [xr, yr] = data_ranges(plot);
  const Scale xs = make_scale(plot.x, xr), ys = make_scale(plot.y, yr);

  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setRenderHint(QPainter::TextAntialiasing, true);
  p.fillRect(area, qcolour(plot.background));

  QFont font("DejaVu Sans");
  font.setPixelSize(13);
  QFont title_font = font;
  title_font.setPixelSize(15);
  title_font.setBold(true);
  p.setFont(font);
  const QFontMetricsF fm(font), tfm(title_font);

  auto label = [&](double v, int decimals) { return QString::number(v, 'f', decimals); };
  double tick_label_w = 0.0;
  for (double t : ys.ticks)
    tick_label_w = std::max(tick_label_w, fm.horizontalAdvance(label(t, ys.decimals)));

  const auto entries = plot.legend == LegendPlace::none ? std::vector<LegendEntry>{} : legend_entries(plot);
  const QSizeF lsize = legend_size(entries, fm);
  const bool outside = plot.legend == LegendPlace::outside_right && !entries.empty();

  const double top = area.top() + (plot.title.empty() ? 12.0 : tfm.height() + 16.0);
  const double left =
      area.left() + 14.0 + (plot.y.label.empty() ? 0.0 : fm.height() + 8.0) + tick_label_w + 8.0;
  const double right = area.right() - 18.0 - (outside ? lsize.width() + 12.0 : 0.0);
  const double bottom =
      area.bottom() - 12.0 - (plot.x.label.empty() ? 0.0 : fm.height() + 6.0) - fm.height() - 8.0;
  const QRectF frame(QPointF(left, top), QPointF(right, bottom));
  if (frame.width() < 20.0 || frame.height() < 20.0) throw std::invalid_argument("plot: area too small");

  auto px = [&](double x) { return frame.left() + (x - xs.lo) / (xs.hi - xs.lo) * frame.width(); };
  auto py = [&](double y) { return frame.bottom() - (y - ys.lo) / (ys.hi - ys.lo) * frame.height(); };

  if (!plot.title.empty()) {
    p.setFont(title_font);
    p.setPen(Qt::black);
    p.drawText(QRectF(area.left(), area.top() + 6.0, area.width(), tfm.height() + 4.0),
               Qt::AlignHCenter | Qt::AlignTop, QString::fromStdString(plot.title));
    p.setFont(font);
  }

  // Grid and ticks.
  p.setPen(QPen(QColor(228, 228, 228), 1.0));
  for (double t : xs.ticks) p.drawLine(QPointF(px(t), frame.top()), QPointF(px(t), frame.bottom()));
  for (double t : ys.ticks) p.drawLine(QPointF(frame.left(), py(t)), QPointF(frame.right(), py(t)));
  p.setPen(QPen(Qt::black, 1.0));
  for (double t : xs.ticks) {
    p.drawLine(QPointF(px(t), frame.bottom()), QPointF(px(t), frame.bottom() + 5.0));
    p.drawText(QRectF(px(t) - 40.0, frame.bottom() + 7.0, 80.0, fm.height()), Qt::AlignHCenter | Qt::AlignTop,
               label(t, xs.decimals));
  }
  for (double t : ys.ticks) {
    p.drawLine(QPointF(frame.left() - 5.0, py(t)), QPointF(frame.left(), py(t)));
    p.drawText(
        QRectF(frame.left() - 8.0 - tick_label_w, py(t) - fm.height() / 2.0, tick_label_w, fm.height()),
        Qt::AlignRight | Qt::AlignVCenter, label(t, ys.decimals));
  }
  if (!plot.x.label.empty())
    p.drawText(QRectF(frame.left(), frame.bottom() + 10.0 + fm.height(), frame.width(), fm.height() + 4.0),
               Qt::AlignHCenter | Qt::AlignTop, QString::fromStdString(plot.x.label));
  if (!plot.y.label.empty()) {
    p.save();
    p.translate(area.left() + 12.0, frame.center().y());
    p.rotate(-90.0);
    p.drawText(QRectF(-frame.height() / 2.0, 0.0, frame.height(), fm.height() + 4.0),
               Qt::AlignHCenter | Qt::AlignTop, QString::fromStdString(plot.y.label));
    p.restore();
  }

  // Data, clipped to the frame.
  p.save();
  p.setClipRect(frame);
  for (const auto& b : plot.bands) {
    QPolygonF poly;
    for (std::size_t i = 0; i < b.x.size(); ++i) poly << QPointF(px(b.x[i]), py(b.high[i]));
    for (std::size_t i = b.x.size(); i-- > 0;) poly << QPointF(px(b.x[i]), py(b.low[i]));
    p.setPen(Qt::NoPen);
    p.setBrush(qcolour(b.colour, b.opacity));
    p.drawPolygon(poly);
    if (b.edge != Stroke::none) {
      p.setPen(QPen(qcolour(b.colour), 1.2, pen_style(b.edge)));
      p.setBrush(Qt::NoBrush);
      for (const auto* bound : {&b.low, &b.high}) {
        QPolygonF line;
        for (std::size_t i = 0; i < b.x.size(); ++i) line << QPointF(px(b.x[i]), py((*bound)[i]));
        p.drawPolyline(line);
      }
    }
  }
  for (const auto& r : plot.references) {
    p.setPen(QPen(qcolour(r.colour), 1.6, pen_style(r.line)));
    p.drawLine(QPointF(px(xs.lo), py(r.intercept + r.slope * xs.lo)),
               QPointF(px(xs.hi), py(r.intercept + r.slope * xs.hi)));
  }
  for (const auto& s : plot.series) {
    if (s.line == Stroke::none) continue;
    QPainterPath path;
    bool open = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        open = false;
        continue;
      }
      const QPointF pt(px(s.x[i]), py(s.y[i]));
      if (open)
        path.lineTo(pt);
      else
        path.moveTo(pt);
      open = true;
    }
    QPen pen(qcolour(s.colour), s.line_width_px, pen_style(s.line));
    pen.setCapStyle(Qt::FlatCap);
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  }
  for (const auto& s : plot.series)
    for (std::size_t i = 0; i < s.y_error.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.y_error[i]) || s.y_error[i] <= 0)
        continue;
      const double cx = px(s.x[i]), bar_top = py(s.y[i] + s.y_error[i]), bar_bottom = py(s.y[i] - s.y_error[i]);
      const double cap = s.marker_size_px * 0.6;
      p.setPen(QPen(qcolour(s.colour), 1.2));
      p.drawLine(QPointF(cx, bar_top), QPointF(cx, bar_bottom));
      p.drawLine(QPointF(cx - cap, bar_top), QPointF(cx + cap, bar_top));
      p.drawLine(QPointF(cx - cap, bar_bottom), QPointF(cx + cap, bar_bottom));
    }
  for (const auto& s : plot.series)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        draw_marker(p, s.marker, QPointF(px(s.x[i]), py(s.y[i])), s.marker_size_px, s.colour, s.filled);
  p.restore();

  p.setPen(QPen(Qt::black, 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawRect(frame);

  if (!entries.empty()) {
    QRectF box(QPointF(0, 0), lsize);
    LegendPlace place = plot.legend;
    if (place == LegendPlace::best) {
      // Count what each corner would hide: series points (curves are sampled densely, so
      // they count too) and band vertices.
      std::size_t fewest = std::numeric_limits<std::size_t>::max();
      for (LegendPlace corner :
           {LegendPlace::top_left, LegendPlace::top_right, LegendPlace::bottom_right, LegendPlace::bottom_left}) {
        QRectF candidate(QPointF(0, 0), lsize);
        if (corner == LegendPlace::top_left) candidate.moveTopLeft(frame.topLeft() + QPointF(8, 8));
        if (corner == LegendPlace::top_right) candidate.moveTopRight(frame.topRight() + QPointF(-8, 8));
        if (corner == LegendPlace::bottom_right) candidate.moveBottomRight(frame.bottomRight() + QPointF(-8, -8));
        if (corner == LegendPlace::bottom_left) candidate.moveBottomLeft(frame.bottomLeft() + QPointF(8, -8));
        std::size_t hidden = 0;
        for (const auto& s : plot.series)
          for (std::size_t i = 0; i < s.x.size(); ++i)
            if (candidate.contains(QPointF(px(s.x[i]), py(s.y[i])))) ++hidden;
        for (const auto& b : plot.bands)
          for (std::size_t i = 0; i < b.x.size(); ++i)
            hidden += candidate.contains(QPointF(px(b.x[i]), py(b.low[i]))) +
                      candidate.contains(QPointF(px(b.x[i]), py(b.high[i])));
        for (const auto& r : plot.references)
          for (int i = 0; i <= 50; ++i) {
            const double x = xs.lo + (xs.hi - xs.lo) * i / 50.0;
            hidden += candidate.contains(QPointF(px(x), py(r.intercept + r.slope * x)));
          }
        if (hidden < fewest) {
          fewest = hidden;
          place = corner;
        }
      }
    }
    switch (place) {
      case LegendPlace::top_left:
        box.moveTopLeft(frame.topLeft() + QPointF(8, 8));
        break;
      case LegendPlace::top_right:
        box.moveTopRight(frame.topRight() + QPointF(-8, 8));
        break;
      case LegendPlace::bottom_left:
        box.moveBottomLeft(frame.bottomLeft() + QPointF(8, -8));
        break;
      case LegendPlace::bottom_right:
        box.moveBottomRight(frame.bottomRight() + QPointF(-8, -8));
        break;
      case LegendPlace::outside_right:
        box.moveTopLeft(QPointF(frame.right() + 12.0, frame.top()));
        break;
      case LegendPlace::best:
      case LegendPlace::none:
        break;
    }
    draw_legend(p, entries, box, fm);
  }
  p.restore();
}

std::string render_png(const Plot& plot, Size size, double pixel_ratio) {
  if (size.width_px <= 0 || size.height_px <= 0 || !(pixel_ratio > 0.0))
    throw std::invalid_argument("render_png: size and pixel ratio must be positive");
  QImage image(static_cast<int>(std::lround(size.width_px * pixel_ratio)),
               static_cast<int>(std::lround(size.height_px * pixel_ratio)), QImage::Format_RGB32);
  image.setDevicePixelRatio(pixel_ratio);
  image.fill(qcolour(plot.background));
  {
    QPainter painter(&image);
    paint(plot, painter, QRectF(0, 0, size.width_px, size.height_px));
  }
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) throw std::runtime_error("render_png: Qt could not encode the PNG");
  return bytes.toStdString();
}

std::string render_svg(const Plot& plot, Size size) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator svg;
  svg.setOutputDevice(&buffer);
  svg.setSize(QSize(size.width_px, size.height_px));
  svg.setViewBox(QRect(0, 0, size.width_px, size.height_px));
  svg.setTitle(QString::fromStdString(plot.title));
  svg.setDescription("draftlab plot");
  {
    QPainter painter(&svg);
    paint(plot, painter, QRectF(0, 0, size.width_px, size.height_px));
  }
  return bytes.toStdString();
}

}  // namespace draftlab::report
