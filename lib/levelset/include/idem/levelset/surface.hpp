// The zero level of a level-set grid as a triangle soup, by marching tetrahedra: each cell is
// split into the six Kuhn tetrahedra around its main diagonal (the same split in every cell, so
// neighbouring cells agree on shared faces, and no ambiguous cases arise), φ is taken linear in
// each tetrahedron and the surface φ = 0 crosses its edges where linear interpolation puts it.
// The area of this mesh is the level set's surface area A (Wadell sphericity); its triangles are
// where surface samples are drawn (idem/levelset/nodes.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "idem/levelset/field.hpp"

namespace idem::levelset {

using Triangle = std::array<Eigen::Vector3d, 3>;

// Triangles of φ = 0 (inside: φ < 0), in the field's frame (m).
std::vector<Triangle> zero_level_triangles(const SampledField& field);

double triangle_area(const Triangle& t);
double total_area(const std::vector<Triangle>& triangles);

}  // namespace idem::levelset
