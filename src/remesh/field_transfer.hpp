// Vertex fields through a restructuring: every final node's values are
// interpolated (barycentric, on the frozen triangle under it) from the
// frozen input; fields flagged ASM_FIELD_CONSERVED are then corrected so
// that each component's surface integral sum_v value_v * area_v (node area
// = a third of the adjacent triangle areas) equals the input's to round-off:
//  - multiplicatively (values *= I_in / I_out) when the component's values
//    are of one sign and both integrals are non-zero with the same sign, so
//    that a positive concentration stays positive;
//  - otherwise additively (values += (I_in - I_out) / total area).
#pragma once

#include "core/surface_mesh.hpp"
#include "remesh/frozen_surface.hpp"
#include "remesh/node_state.hpp"

namespace asmesh {

/// Integral of component c of `field` over the mesh (node values x node areas).
double field_integral(const SurfaceMesh& mesh, const FieldData& field, int c);

/// Sets the fields of `mesh` (same names, order and layout as the frozen
/// mesh's) as described above; `input` gives the integrals to conserve.
void transfer_fields(const FrozenSurface& frozen, const SurfaceMesh& input, SurfaceMesh& mesh,
                     const NodeState& state);

}  // namespace asmesh
