#include "server/gr2to/to_proto.h"

#include <cmath>

#include "server/gr2to/render.h"

namespace hyselam::gr2to {
namespace {

v1::Point2 Point(Vec2 p) {
  v1::Point2 out;
  out.set_x(p.x);
  out.set_y(p.y);
  return out;
}

}  // namespace

v1::Wall ToWallProto(const WallSegment& wall) {
  v1::Wall out;
  const double length = Distance(wall.start, wall.end);
  out.mutable_center()->set_x((wall.start.x + wall.end.x) / 2);
  out.mutable_center()->set_y((wall.start.y + wall.end.y) / 2);
  if (length > 0) {
    // Inward normal of a counter-clockwise outline: to the left of the edge.
    out.mutable_normal()->set_x(-(wall.end.y - wall.start.y) / length);
    out.mutable_normal()->set_y((wall.end.x - wall.start.x) / length);
  }
  out.set_length(length);
  out.set_existence(wall.existence);
  *out.mutable_start() = Point(wall.start);
  *out.mutable_end() = Point(wall.end);
  return out;
}

v1::Topology ToTopologyProto(const Result& result, bool with_labels) {
  v1::Topology topology;
  topology.set_width(result.frame.width);
  topology.set_height(result.frame.height);
  topology.set_resolution(result.frame.resolution);
  topology.mutable_origin()->set_x(result.frame.origin_x);
  topology.mutable_origin()->set_y(result.frame.origin_y);
  topology.mutable_origin()->set_yaw(result.frame.origin_yaw);
  for (const Place& place : result.places) {
    v1::TopologyVertex* vertex = topology.add_vertices();
    vertex->set_index(place.index);
    vertex->set_kind(place.corridor ? v1::PLACE_KIND_CORRIDOR : v1::PLACE_KIND_ROOM);
    *vertex->mutable_center() = Point(place.center);
    vertex->set_area(place.area);
    vertex->set_cells(place.cells);
    for (Vec2 p : place.polygon) *vertex->mutable_polygon()->add_points() = Point(p);
    for (const WallSegment& wall : place.walls) *vertex->add_walls() = ToWallProto(wall);
  }
  for (const Door& door : result.doors) {
    v1::TopologyDoor* out = topology.add_doors();
    out->set_index(door.index);
    *out->mutable_center() = Point(door.center);
    out->set_width(door.width);
    out->set_existence(door.real ? 1 : 0);
    out->set_vertex_a(door.place_a);
    out->set_vertex_b(door.place_b);
    *out->mutable_jamb_a() = Point(door.jamb_a);
    *out->mutable_jamb_b() = Point(door.jamb_b);
  }
  for (const VoronoiNode& node : result.voronoi.nodes) {
    v1::VoronoiGraph::Node* out = topology.mutable_voronoi()->add_nodes();
    *out->mutable_position() = Point(node.position);
    out->set_clearance(node.clearance);
    out->set_degree(node.degree);
  }
  for (const VoronoiEdge& edge : result.voronoi.edges) {
    v1::VoronoiGraph::Edge* out = topology.mutable_voronoi()->add_edges();
    out->set_node_a(edge.node_a);
    out->set_node_b(edge.node_b);
    out->set_length(edge.length);
  }
  if (with_labels) topology.set_labels_png(EncodePng(result.regions));
  return topology;
}

}  // namespace hyselam::gr2to
