#include "idem/levelset/redistance.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <cmath>
#include <limits>
#include <mutex>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::levelset {

void redistance(Array3<float>& phi, double spacing, double exterior_band) {
  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });
  if (!(spacing > 0) || !std::isfinite(spacing) || !(exterior_band > 0))
    throw NumericalError(cat("redistance: spacing ", spacing, ", band ", exterior_band));
  // OpenVDB works in voxels: φ is taken to voxel units here and back to the caller's at the end,
  // so that the result does not depend on the physical voxel size (and OpenVDB's transforms,
  // which refuse scales below ~14 µm in metres, are never asked for one).
  const double h = 1.0;
  const float to_voxels = static_cast<float>(1.0 / spacing);
  for (size_t i = 0; i < phi.size(); ++i) phi.data()[i] *= to_voxels;
  const int nz = static_cast<int>(phi.nz()), ny = static_cast<int>(phi.ny()), nx = static_cast<int>(phi.nx());
  // A narrow band around the zero crossings is active (neighbouring values differ by at most
  // √3 h, so 2.5 h holds both sides of every crossing); the inactive inside is flood-filled with
  // −background, as in any OpenVDB level set, so that the mesher sees no false crossing.
  const float background = static_cast<float>((exterior_band + 1) * h);
  const float active = static_cast<float>(2.5 * h);
  openvdb::FloatGrid::Ptr in = openvdb::FloatGrid::create(background);
  in->setTransform(openvdb::math::Transform::createLinearTransform(h));
  bool negative = false, positive = false;
  {
    auto acc = in->getAccessor();
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const float v = phi(z, y, x);
          negative |= v < 0;
          positive |= v > 0;
          if (std::fabs(v) < active) acc.setValueOn(openvdb::Coord(x, y, z), v);
        }
  }
  if (!negative || !positive) throw NumericalError("redistance: the field has no zero level set");
  openvdb::tools::signedFloodFill(in->tree());
  float deepest = 0;
  for (size_t i = 0; i < phi.size(); ++i) deepest = std::min(deepest, phi.data()[i]);
  const float inside = static_cast<float>(exterior_band);
  openvdb::FloatGrid::Ptr out =
      openvdb::tools::levelSetRebuild(*in, 0.0f, static_cast<float>(exterior_band), inside);
  if (!out) throw NumericalError("redistance: OpenVDB's levelSetRebuild returned no grid");
  const int dilation = static_cast<int>(std::ceil(-deepest / h - inside)) + 2;
  if (dilation > 0)
    out = openvdb::tools::dilateSdf(*out, dilation, openvdb::tools::NN_FACE_EDGE_VERTEX, 1,
                                    openvdb::tools::FastSweepingDomain::SWEEP_LESS_THAN_ISOVALUE);
  auto acc = out->getConstAccessor();
  const float ex = static_cast<float>(exterior_band * h);
  long changed = 0;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const openvdb::Coord c(x, y, z);
        const float v = acc.getValue(c);
        if (!std::isfinite(v)) throw NumericalError(cat("redistance: non-finite distance at voxel (", z, ", ", y, ", ", x, ")"));
        // Outside the exterior band the input is kept (it is beyond every use of φ there).
        if (!acc.isValueOn(c) && v > 0) continue;
        if (v >= ex) continue;
        phi(z, y, x) = v;
        ++changed;
      }
  if (changed == 0) throw NumericalError("redistance: the rebuilt level set is empty");
  const float to_caller = static_cast<float>(spacing);
  for (size_t i = 0; i < phi.size(); ++i) phi.data()[i] *= to_caller;
}

}  // namespace idem::levelset
