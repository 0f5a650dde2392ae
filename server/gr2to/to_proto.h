// Gr2To results as API messages (hyselam.v1.Topology).
#ifndef HYSELAM_SERVER_GR2TO_TO_PROTO_H_
#define HYSELAM_SERVER_GR2TO_TO_PROTO_H_

#include "hyselam/v1/semantic_map.pb.h"
#include "server/gr2to/gr2to.h"

namespace hyselam::gr2to {

v1::Wall ToWallProto(const WallSegment& wall);

// Vertices, doors and the Voronoi graph; when `with_labels`, the 16-bit PNG
// of the places' regions (free cells and the clutter standing on them).
v1::Topology ToTopologyProto(const Result& result, bool with_labels);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_TO_PROTO_H_
