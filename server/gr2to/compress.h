// Gr2To stage 1: compression of a 3D OctoMap into a 2D grid (eq. 4.1) and
// the neighbour filter.
#ifndef HYSELAM_SERVER_GR2TO_COMPRESS_H_
#define HYSELAM_SERVER_GR2TO_COMPRESS_H_

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"
#include "server/gr2to/gridmap_io.h"

namespace octomap {
class OcTree;
}

namespace hyselam::gr2to {

// For each column (x, y), counts the occupied voxels NO (probability above
// p_min) and the free ones NF (below p_max) between zmin and zmax. The
// column is occupied when NO > NOmin and NF < NFmax, free when NF > NFmax,
// unknown otherwise, so furniture lower than the band or short inside it
// vanishes. The grid's lower-left cell is the tree's minimum corner.
// REQUIRES: options with defaults filled (WithDefaults).
// RESOURCE_EXHAUSTED over options.max_cells; INVALID_ARGUMENT for an empty
// tree or a band that misses the tree.
absl::StatusOr<OccupancyGrid> CompressOctree(const octomap::OcTree& tree,
                                             const config::Gr2ToOptions& options);

// Removes occupied cells with no occupied 8-neighbour (they become free)
// and free cells with no free 8-neighbour (they become unknown).
void RemoveIsolatedCells(cv::Mat& cells);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_COMPRESS_H_
