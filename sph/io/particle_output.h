#pragma once
/// @file
/// Particle output: one HDF5 file per output time (`particles/step_NNNNNNNN.h5`, one group per
/// phase, one dataset per output field, and one group per mesh a scene adds: a structure's
/// outline or FE mesh, common/output_mesh.h) and one XDMF index (`particles.xdmf`, a spatial
/// collection of temporal collections, one per phase and mesh, named by it, each holding that
/// block's grid at every output time) that ParaView opens as a time series.  Each phase is a
/// Polyvertex grid with an explicit connectivity (0..N-1, dataset `connectivity` of the phase's
/// group), without which ParaView's Xdmf3 readers make no cells. Every file is written to a
/// temporary name and renamed, so a run that stops keeps every earlier output intact.  Layout:
/// docs/output.md.

#include <string>
#include <utility>
#include <vector>

#include "common/output_mesh.h"
#include "sph/solver/system.h"

namespace caisson::sph::io {

template <int dim>
class ParticleOutput {
public:
  /// Writes below `directory` (creates `directory/particles`).
  explicit ParticleOutput(std::string directory);

  /// Writes every phase's output fields at the system's current time, and the `meshes` (in
  /// the same time step of the index, one grid each; names other than the phases'), and
  /// updates the index.
  void write(ParticleSystem<dim>& system, const std::vector<OutputMesh>& meshes = {});

  /// Restart: forgets (and deletes) the outputs after `time`, re-reading the earlier ones.
  void truncate_after(double time);

  /// Number of outputs written so far (including those found on restart).
  std::size_t size() const { return entries_.size(); }

private:
  struct Entry {
    long step;
    double time;
    /// (block name, its <Grid> with its <Time>) of this output, in the order written
    std::vector<std::pair<std::string, std::string>> grids;
  };
  void write_index() const;

  std::string directory_;
  std::vector<Entry> entries_;
};

} // namespace caisson::sph::io
