#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "walk/model/mesh.hpp"
#include "walk/model/model.hpp"

namespace walk {
namespace {

constexpr const char* kPrefix = "primitive:";

void addTriangle(TriangleMesh& m, int a, int b, int c) {
  m.indices.push_back(a);
  m.indices.push_back(b);
  m.indices.push_back(c);
}

TriangleMesh box(double x, double y, double z) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? 0.5 * x : -0.5 * x, (i & 2) ? 0.5 * y : -0.5 * y, (i & 4) ? 0.5 * z : -0.5 * z);
  // Two triangles per face, wound outwards.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    addTriangle(m, f[0], f[1], f[2]);
    addTriangle(m, f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh cylinder(double radius, double length) {
  TriangleMesh m;
  const int n = kCylinderSides;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), (k == 0 ? -0.5 : 0.5) * length);
    }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, -0.5 * length);
  const int top = bottom + 1;
  m.vertices.emplace_back(0.0, 0.0, 0.5 * length);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    addTriangle(m, i, j, n + j);
    addTriangle(m, i, n + j, n + i);
    addTriangle(m, bottom, j, i);
    addTriangle(m, top, n + i, n + j);
  }
  return m;
}

TriangleMesh sphere(double radius) {
  TriangleMesh m;
  const int rings = kSphereRings, seg = kSphereSegments;
  m.vertices.emplace_back(0.0, 0.0, -radius);  // the lowest point, exact
  for (int r = 1; r < rings; ++r) {
    const double polar = M_PI * r / rings;  // from -z
    for (int s = 0; s < seg; ++s) {
      const double a = 2.0 * M_PI * s / seg;
      m.vertices.emplace_back(radius * std::sin(polar) * std::cos(a), radius * std::sin(polar) * std::sin(a),
                              -radius * std::cos(polar));
    }
  }
  const int north = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, radius);
  auto at = [&](int r, int s) { return 1 + (r - 1) * seg + (s % seg); };
  for (int s = 0; s < seg; ++s) {
    addTriangle(m, 0, at(1, s + 1), at(1, s));
    addTriangle(m, north, at(rings - 1, s), at(rings - 1, s + 1));
    for (int r = 1; r < rings - 1; ++r) {
      addTriangle(m, at(r, s), at(r, s + 1), at(r + 1, s + 1));
      addTriangle(m, at(r, s), at(r + 1, s + 1), at(r + 1, s));
    }
  }
  return m;
}

}  // namespace

std::string primitiveMeshSource(const std::string& kind, const std::vector<double>& size_m) {
  std::ostringstream s;
  s.precision(17);
  s << kPrefix << kind;
  for (double v : size_m) s << ' ' << v;
  return s.str();
}

bool isPrimitiveMeshSource(const std::string& path) { return path.rfind(kPrefix, 0) == 0; }

TriangleMesh primitiveTriangleMesh(const std::string& source) {
  std::istringstream in(source.substr(std::string(kPrefix).size()));
  std::string kind;
  in >> kind;
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  auto sizes = [&](std::size_t n) {
    bool ok = v.size() == n;
    for (double x : v) ok = ok && std::isfinite(x) && x > 0.0;
    if (!ok) throw ModelError("mesh '" + source + "': a " + kind + " needs " + std::to_string(n) + " positive sizes [m]");
  };
  TriangleMesh m;
  if (kind == "box") {
    sizes(3);
    m = box(v[0], v[1], v[2]);
  } else if (kind == "cylinder") {
    sizes(2);
    m = cylinder(v[0], v[1]);
  } else if (kind == "sphere") {
    sizes(1);
    m = sphere(v[0]);
  } else {
    throw ModelError("mesh '" + source + "': unknown primitive '" + kind + "' (box, cylinder, sphere)");
  }
  for (const Eigen::Vector3d& p : m.vertices) m.bounds.extend(p);
  return m;
}

}  // namespace walk
