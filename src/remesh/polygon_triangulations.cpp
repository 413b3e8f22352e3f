#include "remesh/polygon_triangulations.hpp"

#include "core/error.hpp"

namespace asmesh {

namespace {

// Triangulations of the sub-polygon i, i+1, ..., j: the edge (i, j) lies in
// exactly one triangle (i, k, j), i < k < j; recurse on both sides.
std::vector<PolygonTriangulation> enumerate(int i, int j) {
  if (j - i < 2) return {PolygonTriangulation{}};
  std::vector<PolygonTriangulation> all;
  for (int k = i + 1; k < j; ++k)
    for (const PolygonTriangulation& left : enumerate(i, k))
      for (const PolygonTriangulation& right : enumerate(k, j)) {
        PolygonTriangulation t = left;
        t.insert(t.end(), right.begin(), right.end());
        t.push_back({{i, k, j}});
        all.push_back(std::move(t));
      }
  return all;
}

}  // namespace

const std::vector<PolygonTriangulation>& polygon_triangulations(int n) {
  static const std::array<std::vector<PolygonTriangulation>, 8> table = [] {
    std::array<std::vector<PolygonTriangulation>, 8> t;
    for (int m = 3; m <= 7; ++m) t[m] = enumerate(0, m - 1);
    return t;
  }();
  if (n < 3 || n > 7) fail(ASM_E_INTERNAL, "polygon_triangulations: n = ", n, " is not in 3..7");
  return table[n];
}

}  // namespace asmesh
