// All triangulations of a convex polygon with vertices 0 .. n-1 (n = 3 .. 7):
// Catalan(n - 2) of them (1, 2, 5, 14, 42), each n - 2 counter-clockwise
// triangles of polygon indices. Used to fill the hole of a one-node
// subtraction (Fig. 11) with the best of all candidates.
#pragma once

#include <array>
#include <vector>

namespace asmesh {

using PolygonTriangulation = std::vector<std::array<int, 3>>;

/// The triangulations of the n-gon, 3 <= n <= 7 (built once, thread-safe).
const std::vector<PolygonTriangulation>& polygon_triangulations(int n);

}  // namespace asmesh
