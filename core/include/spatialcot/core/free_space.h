// Exact 2D free space: the positions where a footprint (a box at any yaw, or a disc) fits on a
// support among obstacle footprints. The support region eroded by the footprint, minus every
// obstacle grown by it (Minkowski sums and Boolean operations on exact polygon sets, CGAL inside
// core/src/free_space.cc; no CGAL type here). Everything in one planar frame (the support frame S
// or the table frame T), metres.
//
// What is exact and what is approximated: boxes (any yaw) and polygons are exact. A disc — a disc
// footprint, a disc obstacle, and the rounding that a clearance or an edge margin adds to any
// shape — is replaced by a regular polygon with n sides: the fewest (a multiple of 4, at least 8,
// at most FreeSpaceOptions::disc_segments) whose excess over the disc, rho * (1 / cos(pi / n) -
// 1), is at most FreeSpaceOptions::disc_error_m, where rho is the radius replaced (footprint
// radius + obstacle radius + clearance for an obstacle, footprint radius + edge margin for the
// region). By default (kCircumscribed) the polygon contains the disc: every position in the free
// space is truly free, and the free space misses at most max(disc_error_m, rho * (1 / cos(pi /
// disc_segments) - 1)) of the exact one along its boundary: 0.5 mm up to rho = 10.3 cm, 0.48 % of
// rho beyond (0.73 mm for rho = 15 cm). kInscribed gives a superset instead (positions up to
// rho * (1 - cos(pi / n)) too close), for upper bounds only.
// On top of this, kSafetyMargin_m is added to the clearance and the edge margin, so that rounding
// a position of the exact polygon set to double never makes it collide.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"

namespace spatialcot {

/// A footprint at a pose (an obstacle), in the free space's frame.
struct PlacedFootprint {
  Footprint footprint;
  Pose2 pose;
};

/// A polygon with holes: `outer` counter-clockwise, each hole clockwise (no repeated last vertex).
struct PolygonWithHoles2 {
  Polygon2 outer;
  std::vector<Polygon2> holes;
};

/// How a disc becomes a polygon (see the file comment for the bounds).
enum class DiscPolygon {
  kCircumscribed,  // the polygon contains the disc: conservative, free positions truly free
  kInscribed,      // the disc contains the polygon: a superset of the free space (upper bounds)
};

/// Added to the clearance and to the edge margin (metres): a position of the exact polygon set
/// rounded to double stays truly free.
inline constexpr double kSafetyMargin_m = 1e-9;

struct FreeSpaceOptions {
  /// Least gap between the placed footprint and every obstacle (as FootprintsOverlap's
  /// clearance: positions with FootprintSignedDistance >= clearance_m are free).
  double clearance_m = 0.0;
  /// Least distance from the placed footprint to the region's boundary (inside it).
  double edge_margin_m = 0.0;
  /// Most sides of the regular polygon that replaces a disc (a multiple of 4 in [8, 1024]).
  int disc_segments = 32;
  /// Largest excess of that polygon over its disc wanted (>= 0; 0: always disc_segments sides).
  double disc_error_m = 0.0005;
  DiscPolygon disc_polygon = DiscPolygon::kCircumscribed;
  /// Precision of LargestFreeDisc's bisection on the diameter (> 0).
  double disc_tolerance_m = 0.001;
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// The free positions of one footprint's centre at one yaw: a value (copies share the immutable
/// polygon set). An empty free space is an answer (nothing fits), not an error.
class FreeSpace {
 public:
  /// The empty free space.
  FreeSpace();

  bool empty() const;
  /// Area of the free positions, square metres.
  double Area() const;
  /// True when the footprint centred at p (at the free space's yaw) is free; the boundary counts.
  bool Contains(const Vector2& p) const;
  /// The free position nearest p (p itself when free): the exact nearest point of the polygon
  /// set, rounded to double. nullopt when the free space is empty.
  std::optional<Vector2> Nearest(const Vector2& p) const;
  /// The free position nearest p that is at least `min_distance_m` from p (a spot that is a move
  /// away): the nearest point of the free space minus the polygon that circumscribes the disc of
  /// that radius (the options' disc polygon), so it may be up to that polygon's excess (see the
  /// file comment) farther than the exact answer. nullopt when there is none. Throws
  /// std::invalid_argument for a negative or non-finite distance or point.
  std::optional<Vector2> Nearest(const Vector2& p, double min_distance_m) const;
  /// The free positions that are also inside the footprint's placement in `zone` with
  /// `margin_m` (the footprint at least margin_m inside the simple polygon `zone`, either
  /// orientation). Throws std::invalid_argument for a bad polygon or margin.
  FreeSpace Within(const Polygon2& zone, double margin_m = 0.0) const;
  /// The free positions whose centre lies in the simple polygon `polygon` (a half-plane or a
  /// convex zone of the centre, e.g. for a relation).
  FreeSpace IntersectCentres(const Polygon2& polygon) const;
  /// The free positions whose centre lies outside the simple polygon `polygon`.
  FreeSpace SubtractCentres(const Polygon2& polygon) const;
  /// The free positions whose centre lies outside every one of the simple polygons.
  FreeSpace SubtractCentres(const std::vector<Polygon2>& polygons) const;
  /// The free positions clear of one more obstacle (with the free space's clearance).
  FreeSpace Without(const PlacedFootprint& obstacle) const;
  /// The free positions also clear of `obstacles` by `clearance_m` (finite, >= 0).
  FreeSpace Without(const std::vector<PlacedFootprint>& obstacles, double clearance_m) const;
  /// The free positions as polygons with holes (double coordinates), for drawing and tests.
  std::vector<PolygonWithHoles2> Polygons() const;

  /// The polygon set and what made it (defined in free_space.cc only).
  struct Impl;
  explicit FreeSpace(std::shared_ptr<const Impl> impl);

 private:
  std::shared_ptr<const Impl> impl_;
};

/// The free space of `footprint` at `yaw_rad` in the simple polygon `region` (convex or not,
/// either orientation) among `obstacles`: the positions of its centre where it lies inside the
/// region by options.edge_margin_m and at least options.clearance_m from every obstacle.
/// Throws std::invalid_argument for a region with fewer than 3 distinct vertices, a non-finite
/// or self-intersecting one, a footprint or obstacle with a negative or non-finite size or pose,
/// or invalid options.
FreeSpace ComputeFreeSpace(const Polygon2& region, const std::vector<PlacedFootprint>& obstacles,
                           const Footprint& footprint, double yaw_rad,
                           const FreeSpaceOptions& options = {});

/// The largest disc footprint that fits in `region` among `obstacles` with the options'
/// clearance and edge margin: its centre and radius (what an empty free space can say: "no spot
/// for the bowl: largest free disc 9 cm"). Found by bisection on the diameter to
/// options.disc_tolerance_m, each step a ComputeFreeSpace; the disc returned fits (with
/// kCircumscribed; the exact largest is at most tolerance + the polygon bound larger).
/// nullopt when not even a point is free.
std::optional<Circle> LargestFreeDisc(const Polygon2& region,
                                      const std::vector<PlacedFootprint>& obstacles,
                                      const FreeSpaceOptions& options = {});

}  // namespace spatialcot
