#pragma once
/// @file
/// Checkpoints: everything a run needs to continue bit-for-bit, in one HDF5 file.
///
/// Layout (docs/output.md): attributes `format`, `time`, `step`, `previous_dt`,
/// `dt_criterion`, `scene_type`; one group per phase (`water`, `soil`, `walls`) holding *every*
/// per-particle array of the phase (state and the last step's derived fields alike, so that
/// nothing read before it is recomputed can differ) in the phase's current order, flattened to
/// doubles or integers; group `state` holds the StateArchive (the run loop's counters, the
/// scene's accumulators, the structure's state) as one dataset per entry, texts as character
/// datasets.  A file is written to a temporary name and renamed, so a stop while writing leaves
/// the previous checkpoint intact.
///
/// Integrity (format 2): every dataset carries the checksum of its values (attribute
/// `checksum`, 64-bit FNV-1a as 16 hex digits), and the file one over every object's path,
/// every attribute and every dataset's checksum.  Opening a checkpoint checks them all: a
/// damaged file is refused with an InputError naming the file and the dataset, and a file that
/// is not HDF5, truncated or unreadable with one line naming the file (HDF5's own error trace
/// is silenced).  Format 1 files (no checksums) are read with a warning.

#include <string>

#include "common/state.h"
#include "sph/solver/system.h"

namespace caisson::sph::io {

/// Writes the particle system and `state` to `path` (atomically).
template <int dim>
void write_checkpoint(const std::string& path, ParticleSystem<dim>& system,
                      const StateArchive& state, const std::string& scene_type);

/// What read_checkpoint_header() finds without touching a particle system.
struct CheckpointHeader {
  double time = 0.0;
  long step = 0;
  std::string scene_type;
};

/// Opens `path`, checks its checksums and reads its header (InputError if it is missing, not a
/// checkpoint, or damaged).
CheckpointHeader read_checkpoint_header(const std::string& path);

/// The text `name` of the checkpoint's state archive (StateArchive::put_text, e.g. the run
/// loop's "run.parameters"); empty if it has none.  InputError as read_checkpoint_header().
std::string read_checkpoint_text(const std::string& path, const std::string& name);

/// Replaces the particle arrays and the clock of `system` (already built by the same scene) by
/// the checkpoint's, and fills `state`.  A phase in the file that the system lacks, or the
/// reverse, is an InputError.
template <int dim>
void read_checkpoint(const std::string& path, ParticleSystem<dim>& system, StateArchive& state);

} // namespace caisson::sph::io
