#include "cutfold/render/render.hpp"

#include "cutfold/error.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <cstdio>
#include <limits>

namespace cutfold {
namespace {

std::array<double, 3> sample(const Image& t, double u, double v) {
  // Outside the unit square the texture repeats (a sphere mapping's seam
  // faces pass u = 1), as engines' default wrapping does.
  if (u < 0 || u > 1) u -= std::floor(u);
  if (v < 0 || v > 1) v -= std::floor(v);
  double x = u * (t.width - 1), y = (1.0 - v) * (t.height - 1);
  int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  int x1 = std::min(x0 + 1, t.width - 1), y1 = std::min(y0 + 1, t.height - 1);
  double fx = x - x0, fy = y - y0;
  std::array<double, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] = (1 - fx) * (1 - fy) * t.at(x0, y0)[k] + fx * (1 - fy) * t.at(x1, y0)[k] +
           (1 - fx) * fy * t.at(x0, y1)[k] + fx * fy * t.at(x1, y1)[k];
  return c;
}

}  // namespace

namespace {

// A perspective camera fitted to a point set: looking along the axis of
// least spread, the axis of most spread horizontal.
struct Camera {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ(), right = Eigen::Vector3d::UnitX(),
                  up = Eigen::Vector3d::UnitY();
  double radius = 1;
};

// The camera fitted to every point of the sets (not copied): their centroid,
// the axes of their covariance, the largest distance from the centroid.
Camera fit_camera(const std::vector<const std::vector<std::array<double, 3>>*>& sets) {
  Camera cam;
  std::size_t n = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto* set : sets)
    for (const auto& p : *set) c += Eigen::Vector3d(p[0], p[1], p[2]), ++n;
  if (n == 0) return cam;
  c /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double radius = 0;
  for (const auto* set : sets)
    for (const auto& p : *set) {
      Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - c;
      cov += d * d.transpose();
      radius = std::max(radius, d.norm());
    }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  cam.centre = c;
  cam.axis = es.eigenvectors().col(0);   // least spread
  cam.right = es.eigenvectors().col(2);  // most spread: horizontal
  cam.up = cam.axis.cross(cam.right).normalized();
  // The eigenvectors' signs are arbitrary: turn the view half round its
  // axis when that makes the world axis nearest `up` point up (models are
  // mostly made y-up or z-up, so they are not drawn upside down).
  Eigen::Index k = 0;
  cam.up.cwiseAbs().maxCoeff(&k);
  if (cam.up[k] < 0) cam.up = -cam.up, cam.right = -cam.right;
  cam.radius = radius > 0 ? radius : 1;
  return cam;
}

Camera fit_camera(const std::vector<std::array<double, 3>>& positions) { return fit_camera({&positions}); }

const std::vector<std::array<double, 3>> kNoNormals;

}  // namespace

PictureView picture_view(const std::vector<std::array<double, 3>>& positions) {
  const Camera cam = fit_camera(positions);
  PictureView v;
  for (int k = 0; k < 3; ++k) v.centre[k] = cam.centre[k], v.from[k] = cam.axis[k], v.up[k] = cam.up[k];
  v.radius = cam.radius;
  return v;
}

namespace {

// One S x S view of `mesh` (or of its faces and uv at `positions`, shaded by
// `normals` when given) into `out` at column offset `x_offset`: front
// (view 0) looks along -axis from +axis; back (1) from the other side,
// mirrored horizontally so the picture is not a reflection.
void draw_view(Image& out, int x_offset, int S, const TexturedMesh& mesh, const Image& texture, const Camera& cam,
               int view, const std::vector<std::array<double, 3>>* positions = nullptr,
               const std::vector<std::array<double, 3>>* normals = nullptr) {
  const std::vector<std::array<double, 3>>& pos = positions ? *positions : mesh.positions;
  const std::vector<std::array<double, 3>>& nor = normals ? *normals : kNoNormals;
  const double dist = 3.2 * cam.radius;
  const double focal = 0.5 * S * dist / (1.08 * cam.radius);
  const Eigen::Vector3d fwd = view == 0 ? Eigen::Vector3d(-cam.axis) : cam.axis;
  const Eigen::Vector3d rgt = view == 0 ? cam.right : Eigen::Vector3d(-cam.right);
  const Eigen::Vector3d& up = cam.up;
  const Eigen::Vector3d eye = cam.centre - fwd * dist;
  std::vector<double> zbuf(static_cast<std::size_t>(S) * S, std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < mesh.position_faces.size(); ++f) {
    Eigen::Vector3d P[3];
    double sx[3], sy[3], iz[3];
    bool behind = false;
    for (int k = 0; k < 3; ++k) {
      const auto& p = pos[mesh.position_faces[f][k]];
      P[k] = Eigen::Vector3d(p[0], p[1], p[2]);
      Eigen::Vector3d d = P[k] - eye;
      double z = d.dot(fwd);
      if (z <= 1e-9) behind = true;
      iz[k] = 1.0 / z;
      sx[k] = 0.5 * S + focal * d.dot(rgt) * iz[k];
      sy[k] = 0.5 * S - focal * d.dot(up) * iz[k];
    }
    if (behind) continue;
    // The pixels whose centres (x + 0.5, y + 0.5) lie in the triangle's
    // bounding box: none for most faces of a dense mesh in a small view.
    // (Clamped to the view before the cast: a point near the eye's plane
    // projects far outside any int.)
    const double lo = 0, hi = S - 1.0;
    const int x0 = static_cast<int>(std::clamp(std::ceil(std::min({sx[0], sx[1], sx[2]}) - 0.5), lo, hi + 1));
    const int x1 = static_cast<int>(std::clamp(std::floor(std::max({sx[0], sx[1], sx[2]}) - 0.5), lo - 1, hi));
    const int y0 = static_cast<int>(std::clamp(std::ceil(std::min({sy[0], sy[1], sy[2]}) - 0.5), lo, hi + 1));
    const int y1 = static_cast<int>(std::clamp(std::floor(std::max({sy[0], sy[1], sy[2]}) - 0.5), lo - 1, hi));
    if (x0 > x1 || y0 > y1) continue;
    Eigen::Vector3d n = (P[1] - P[0]).cross(P[2] - P[0]);
    double nn = n.norm();
    const double flat_shade = nn > 0 ? 0.3 + 0.7 * std::abs(n.dot(fwd)) / nn : 0.3;
    const bool smooth = !nor.empty();
    Eigen::Vector3d N[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    if (smooth)
      for (int k = 0; k < 3; ++k) {
        const auto& q = nor[mesh.position_faces[f][k]];
        N[k] = Eigen::Vector3d(q[0], q[1], q[2]);
      }
    const auto& U0 = mesh.uv[mesh.uv_faces[f][0]];
    const auto& U1 = mesh.uv[mesh.uv_faces[f][1]];
    const auto& U2 = mesh.uv[mesh.uv_faces[f][2]];
    double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (area == 0) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        double px = x + 0.5, py = y + 0.5;
        double b0 = ((sx[1] - px) * (sy[2] - py) - (sx[2] - px) * (sy[1] - py)) / area;
        double b1 = ((sx[2] - px) * (sy[0] - py) - (sx[0] - px) * (sy[2] - py)) / area;
        double b2 = 1 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        double w = b0 * iz[0] + b1 * iz[1] + b2 * iz[2];  // 1/z, linear on screen
        double z = 1.0 / w;
        double& zb = zbuf[static_cast<std::size_t>(y) * S + x];
        if (z >= zb) continue;
        zb = z;
        double u = (b0 * U0[0] * iz[0] + b1 * U1[0] * iz[1] + b2 * U2[0] * iz[2]) * z;
        double v = (b0 * U0[1] * iz[0] + b1 * U1[1] * iz[1] + b2 * U2[1] * iz[2]) * z;
        auto col = sample(texture, u, v);
        double shade = flat_shade;
        if (smooth) {
          const Eigen::Vector3d m = (b0 * iz[0] * N[0] + b1 * iz[1] * N[1] + b2 * iz[2] * N[2]) * z;
          const double mm = m.norm();
          shade = mm > 0 ? 0.3 + 0.7 * std::abs(m.dot(fwd)) / mm : 0.3;
        }
        std::uint8_t* o = out.at(x_offset + x, y);
        for (int k = 0; k < 3; ++k) o[k] = static_cast<std::uint8_t>(std::clamp(col[k] * shade, 0.0, 255.0));
      }
  }
}

Image blank(int width, int height) {
  Image out;
  out.width = width;
  out.height = height;
  out.rgb.assign(3 * static_cast<std::size_t>(out.width) * out.height, 235);
  return out;
}

}  // namespace

Image render_front_back(const TexturedMesh& mesh, const Image& texture, const RenderOptions& options) {
  const int S = options.view_size;
  Image out = blank(2 * S, S);
  if (mesh.positions.empty()) return out;
  const Camera cam = fit_camera(mesh.positions);
  for (int view = 0; view < 2; ++view) draw_view(out, view * S, S, mesh, texture, cam, view);
  return out;
}

Image render_side_by_side(const std::vector<TexturedMesh>& meshes, const Image& texture, const RenderOptions& options,
                          const std::array<double, 3>* facing) {
  const int S = options.view_size;
  Image out = blank(S * static_cast<int>(std::max<std::size_t>(1, meshes.size())), S);
  if (meshes.empty() || meshes[0].positions.empty()) return out;
  Camera cam = fit_camera(meshes[0].positions);
  if (facing) {
    // Look at the centre from the side of `facing`: the front view's eye
    // is at centre + axis * distance.
    Eigen::Vector3d a = Eigen::Vector3d((*facing)[0], (*facing)[1], (*facing)[2]) - cam.centre;
    if (a.norm() > 0) {
      a.normalize();
      Eigen::Vector3d r = cam.right - cam.right.dot(a) * a;
      if (r.norm() < 1e-6) r = cam.up - cam.up.dot(a) * a;
      cam.axis = a;
      cam.right = r.normalized();
      cam.up = cam.axis.cross(cam.right).normalized();
    }
  }
  for (std::size_t m = 0; m < meshes.size(); ++m) draw_view(out, static_cast<int>(m) * S, S, meshes[m], texture, cam, 0);
  return out;
}

Image render_frames(const TexturedMesh& shape, const std::vector<FrameView>& frames, const Image& texture,
                    const RenderOptions& options) {
  const int S = options.view_size;
  Image out = blank(S * static_cast<int>(std::max<std::size_t>(1, frames.size())), S);
  if (frames.empty()) return out;
  std::vector<const std::vector<std::array<double, 3>>*> sets;
  std::size_t points = 0;
  for (const auto& f : frames) sets.push_back(f.positions), points += f.positions->size();
  if (points == 0) return out;
  const Camera cam = fit_camera(sets);
  for (std::size_t m = 0; m < frames.size(); ++m)
    draw_view(out, static_cast<int>(m) * S, S, shape, texture, cam, 0, frames[m].positions, frames[m].normals);
  return out;
}

namespace {
// Pixels of a segment, `r` pixels thick.
void draw_segment(Image& out, double x0, double y0, double x1, double y1, int r, std::array<std::uint8_t, 3> c) {
  const int steps = 1 + static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0))));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const int x = static_cast<int>(x0 + t * (x1 - x0)), y = static_cast<int>(y0 + t * (y1 - y0));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (x + dx < 0 || y + dy < 0 || x + dx >= out.width || y + dy >= out.height) continue;
        std::uint8_t* o = out.at(x + dx, y + dy);
        for (int k = 0; k < 3; ++k) o[k] = c[k];
      }
  }
}

// Fills and outlines faces into `out`, the box [lo, lo + span]^2 mapped to
// the picture with a 3% margin, v up; marked faces last, with a marker.
void draw_layout(Image& out, const double lo[2], double span, const std::vector<std::array<double, 2>>& uv,
                 const std::vector<std::array<std::uint32_t, 3>>& faces,
                 const std::vector<std::array<std::uint8_t, 3>>& colour, const std::vector<std::uint32_t>& marked) {
  const int size = out.width;
  double scale = 0.94 * size / span, off = 0.03 * size;
  auto X = [&](const std::array<double, 2>& p) { return off + (p[0] - lo[0]) * scale; };
  auto Y = [&](const std::array<double, 2>& p) { return size - off - (p[1] - lo[1]) * scale; };
  std::vector<char> is_marked(faces.size(), 0);
  for (auto f : marked) is_marked[f] = 1;
  std::vector<std::uint32_t> order;
  for (std::uint32_t f = 0; f < faces.size(); ++f)
    if (!is_marked[f]) order.push_back(f);
  order.insert(order.end(), marked.begin(), marked.end());
  // Outlines only when the faces are large enough on average (30 pixels):
  // on dense meshes they would hide the colours.
  double pixel_area = 0;
  for (const auto& t : faces) {
    const auto &a = uv[t[0]], &b = uv[t[1]], &c = uv[t[2]];
    pixel_area += std::abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])) / 2 * scale * scale;
  }
  const bool outline = faces.empty() || pixel_area >= 30.0 * static_cast<double>(faces.size());
  for (std::uint32_t f : order) {
    double sx[3], sy[3];
    for (int k = 0; k < 3; ++k) {
      sx[k] = X(uv[faces[f][k]]);
      sy[k] = Y(uv[faces[f][k]]);
    }
    double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    int x0 = std::max(0, static_cast<int>(std::floor(std::min({sx[0], sx[1], sx[2]}))));
    int x1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({sx[0], sx[1], sx[2]}))));
    int y0 = std::max(0, static_cast<int>(std::floor(std::min({sy[0], sy[1], sy[2]}))));
    int y1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
    const bool tiny = std::abs(area) < 1.0 && x1 - x0 <= 2 && y1 - y0 <= 2;  // a speck: fill its box so it shows
    if (std::abs(area) < 1.0 && !tiny) {
      // A sliver thinner than a pixel: its edges, so it shows without
      // painting its bounding box.
      const std::array<std::uint8_t, 3> c{static_cast<std::uint8_t>(colour[f][0] / 2),
                                          static_cast<std::uint8_t>(colour[f][1] / 2),
                                          static_cast<std::uint8_t>(colour[f][2] / 2)};
      for (int k = 0; k < 3; ++k) draw_segment(out, sx[k], sy[k], sx[(k + 1) % 3], sy[(k + 1) % 3], 0, c);
      continue;
    }
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        bool inside = tiny;
        if (!tiny) {
          double px = x + 0.5, py = y + 0.5;
          double b0 = ((sx[1] - px) * (sy[2] - py) - (sx[2] - px) * (sy[1] - py)) / area;
          double b1 = ((sx[2] - px) * (sy[0] - py) - (sx[0] - px) * (sy[2] - py)) / area;
          double b2 = 1 - b0 - b1;
          inside = b0 >= 0 && b1 >= 0 && b2 >= 0;
          double edge = std::min({b0, b1, b2}) * std::abs(area) /
                        std::max({std::hypot(sx[1] - sx[0], sy[1] - sy[0]), std::hypot(sx[2] - sx[1], sy[2] - sy[1]),
                                  std::hypot(sx[0] - sx[2], sy[0] - sy[2])});
          if (inside && edge < 0.6 && outline) {  // outline
            std::uint8_t* o = out.at(x, y);
            for (int k = 0; k < 3; ++k) o[k] = static_cast<std::uint8_t>(colour[f][k] / 2);
            continue;
          }
        }
        if (inside) {
          std::uint8_t* o = out.at(x, y);
          for (int k = 0; k < 3; ++k) o[k] = colour[f][k];
        }
      }
  }
  for (auto f : marked) {
    double cx = 0, cy = 0;
    for (int k = 0; k < 3; ++k) {
      cx += X(uv[faces[f][k]]) / 3;
      cy += Y(uv[faces[f][k]]) / 3;
    }
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx) {
        int x = static_cast<int>(cx) + dx, y = static_cast<int>(cy) + dy;
        if (x < 0 || y < 0 || x >= size || y >= size) continue;
        bool ring = std::max(std::abs(dx), std::abs(dy)) == 4;
        std::uint8_t* o = out.at(x, y);
        for (int k = 0; k < 3; ++k) o[k] = ring ? 0 : colour[f][k];
      }
  }
}

}  // namespace

Image render_uv_layout(const std::vector<std::array<double, 2>>& uv,
                       const std::vector<std::array<std::uint32_t, 3>>& faces,
                       const std::vector<std::array<std::uint8_t, 3>>& colour,
                       const std::vector<std::uint32_t>& marked, int size) {
  Image out;
  out.width = out.height = size;
  out.rgb.assign(3 * static_cast<std::size_t>(size) * size, 255);
  if (uv.empty()) return out;
  double lo[2] = {uv[0][0], uv[0][1]}, hi[2] = {uv[0][0], uv[0][1]};
  for (const auto& p : uv)
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  draw_layout(out, lo, std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300}), uv, faces, colour, marked);
  return out;
}

Image render_drawing(const std::vector<std::array<double, 2>>& uv, const std::vector<std::array<std::uint32_t, 3>>& faces,
                     const std::vector<std::array<std::uint8_t, 3>>& colour, const std::vector<std::uint32_t>& boundary,
                     const std::vector<std::uint32_t>& corners, int size) {
  Image out;
  out.width = out.height = size;
  out.rgb.assign(3 * static_cast<std::size_t>(size) * size, 255);
  const double lo[2] = {0, 0};
  draw_layout(out, lo, 1.0, uv, faces, colour, {});
  const double scale = 0.94 * size, off = 0.03 * size;
  auto X = [&](double u) { return off + u * scale; };
  auto Y = [&](double v) { return size - off - v * scale; };
  const std::array<std::uint8_t, 3> grey{150, 150, 150}, black{0, 0, 0}, red{220, 20, 20};
  const double sq[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
  for (int k = 0; k < 4; ++k) draw_segment(out, X(sq[k][0]), Y(sq[k][1]), X(sq[k + 1][0]), Y(sq[k + 1][1]), 0, grey);
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    const auto &p = uv[boundary[i]], &q = uv[boundary[(i + 1) % boundary.size()]];
    draw_segment(out, X(p[0]), Y(p[1]), X(q[0]), Y(q[1]), 1, black);
  }
  for (auto c : corners) draw_segment(out, X(uv[c][0]), Y(uv[c][1]), X(uv[c][0]), Y(uv[c][1]), 5, red);
  return out;
}

// Area ratio on a log scale: blue below 1 (less texture than its share),
// white at 1, red above; saturated at 1/1000 and 1000.
std::vector<std::array<std::uint8_t, 3>> area_ratio_colours(const std::vector<double>& ratio) {
  std::vector<std::array<std::uint8_t, 3>> out(ratio.size());
  for (std::size_t f = 0; f < ratio.size(); ++f) {
    const double r = ratio[f];
    const double t = r > 0 ? std::clamp(std::log10(r) / 3, -1.0, 1.0) : -1.0;
    const auto fade = [](double x) { return static_cast<std::uint8_t>(std::lround(255 * (1 - 0.85 * x))); };
    out[f] = t < 0 ? std::array<std::uint8_t, 3>{fade(-t), fade(-t * 0.6), 255}
                   : std::array<std::uint8_t, 3>{255, fade(t * 0.8), fade(t)};
  }
  return out;
}

// The drawing as SVG: the unit square, every face with its colour, the
// boundary and corners; coordinates with 9 digits (a picture, not data).
std::string drawing_svg(const std::vector<std::array<double, 2>>& uv,
                        const std::vector<std::array<std::uint32_t, 3>>& faces,
                        const std::vector<std::array<std::uint8_t, 3>>& colour, const std::vector<std::uint32_t>& boundary,
                        const std::vector<std::uint32_t>& corners, const std::string& method) {
  std::string s;
  s.reserve(80 * faces.size() + 1000);
  char buf[160];
  auto P = [&](std::uint32_t v) {
    std::snprintf(buf, sizeof buf, "%.9g,%.9g", 1000 * uv[v][0], 1000 * (1 - uv[v][1]));
    return std::string(buf);
  };
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"-30 -30 1060 1060\" width=\"1060\" height=\"1060\">\n";
  s += "<title>cutfold drawing (" + method + "): faces coloured by area ratio, log scale (blue 1/1000, white 1, red 1000)</title>\n";
  s += "<rect x=\"0\" y=\"0\" width=\"1000\" height=\"1000\" fill=\"none\" stroke=\"#999\" stroke-width=\"1\"/>\n";
  s += "<g stroke=\"#333\" stroke-width=\"0.3\" stroke-linejoin=\"round\">\n";
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", colour[f][0], colour[f][1], colour[f][2]);
    const std::string fill = buf;
    s += "<polygon points=\"" + P(faces[f][0]) + " " + P(faces[f][1]) + " " + P(faces[f][2]) + "\" fill=\"" + fill + "\"/>\n";
  }
  s += "</g>\n<polygon fill=\"none\" stroke=\"#000\" stroke-width=\"2\" points=\"";
  for (auto v : boundary) s += P(v) + " ";
  s += "\"/>\n";
  for (auto c : corners) {
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.9g\" cy=\"%.9g\" r=\"7\" fill=\"#d01010\"/>\n", 1000 * uv[c][0],
                  1000 * (1 - uv[c][1]));
    s += buf;
  }
  s += "</svg>\n";
  return s;
}

Image stack_vertically(const std::vector<Image>& rows) {
  Image out;
  if (rows.empty()) return out;
  out.width = rows.front().width;
  out.height = 0;
  for (const Image& r : rows) {
    if (r.width != out.width) throw Unsupported("stack_vertically: pictures of different widths");
    out.height += r.height;
    out.rgb.insert(out.rgb.end(), r.rgb.begin(), r.rgb.end());
  }
  return out;
}

}  // namespace cutfold
