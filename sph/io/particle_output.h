#pragma once
/// @file
/// Particle output: one HDF5 file per output time (`particles/step_NNNNNNNN.h5`, one group per
/// phase, one dataset per output field) and one XDMF index (`particles.xdmf`, a temporal
/// collection of spatial collections, one grid per phase) that ParaView opens as a time series.
/// Every file is written to a temporary name and renamed, so a run that stops keeps every
/// earlier output intact.  Layout: docs/output.md.

#include <string>
#include <vector>

#include "sph/solver/system.h"

namespace caisson::sph::io {

template <int dim>
class ParticleOutput {
public:
  /// Writes below `directory` (creates `directory/particles`).
  explicit ParticleOutput(std::string directory);

  /// Writes every phase's output fields at the system's current time and updates the index.
  void write(ParticleSystem<dim>& system);

  /// Restart: forgets (and deletes) the outputs after `time`, re-reading the earlier ones.
  void truncate_after(double time);

  /// Number of outputs written so far (including those found on restart).
  std::size_t size() const { return entries_.size(); }

private:
  struct Entry {
    long step;
    double time;
    std::string xml; ///< the <Grid> block of this output in the index
  };
  void write_index() const;

  std::string directory_;
  std::vector<Entry> entries_;
};

} // namespace caisson::sph::io
