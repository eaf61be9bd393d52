// Pinhole camera model and the one place where image coordinates meet metric frames.
//
// Three image coordinate systems:
//  - pixel (u, v): u right, v down, continuous, the centre of the top-left pixel at (0.5, 0.5);
//  - normalized (x, y): the paper's coordinates, x = u / width, y = v / height, both in [0, 1],
//    origin at the top-left corner of the image;
//  - camera frame C: x right, y down, z forward (optical axis), metres.
#pragma once

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/status.h"

namespace spatialcot {

/// Pinhole intrinsics in pixels. Throws std::invalid_argument from Validate() on bad values.
struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 525.0;
  double fy_px = 525.0;
  double cx_px = 320.0;
  double cy_px = 240.0;

  /// Intrinsics with a given horizontal field of view and the principal point at the centre.
  static CameraIntrinsics FromFieldOfView(int width_px, int height_px, double hfov_rad);
  void Validate() const;
};

/// A pinhole camera with pose X_WC (camera frame C in world frame W).
class PinholeCamera {
 public:
  PinholeCamera(const CameraIntrinsics& intrinsics, const Isometry3& X_WC);
  /// A camera at p_WC looking at p_WT with world `up` roughly up in the image. Throws when the
  /// view direction is zero or parallel to up.
  static PinholeCamera LookAt(const CameraIntrinsics& intrinsics, const Vector3& p_WC,
                              const Vector3& p_WT, const Vector3& up_W = Vector3::UnitZ());

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const Isometry3& X_WC() const { return X_WC_; }
  int width_px() const { return intrinsics_.width_px; }
  int height_px() const { return intrinsics_.height_px; }

  Vector2 PixelToNormalized(const Vector2& uv_px) const;
  Vector2 NormalizedToPixel(const Vector2& xy_norm) const;
  /// True when 0 <= x, y <= 1.
  static bool InImage(const Vector2& xy_norm);

  /// The world-frame ray through a normalized image point (any value, in the image or not).
  Ray RayThroughNormalized(const Vector2& xy_norm) const;
  /// The world-frame ray through a pixel point.
  Ray RayThroughPixel(const Vector2& uv_px) const;

  /// Projects a world point to normalized coordinates. Error (kOutOfRange) when the point is on or
  /// behind the camera's image plane (z_C <= 1e-9 m). The result may lie outside [0, 1].
  Result<Vector2> ProjectToNormalized(const Vector3& p_W) const;
  /// The same as a pixel point.
  Result<Vector2> ProjectToPixel(const Vector3& p_W) const;
  /// Depth (z in C) of a world point; negative behind the camera.
  double Depth(const Vector3& p_W) const;

  /// The point where the ray through xy_norm meets `plane_W`. Errors: ray parallel to the plane,
  /// or the plane behind the camera along that ray (kOutOfRange).
  Result<Vector3> NormalizedToPlane(const Vector2& xy_norm, const Plane& plane_W) const;

 private:
  CameraIntrinsics intrinsics_;
  Isometry3 X_WC_;
};

/// Intersection of a ray with a plane: error (kOutOfRange) when parallel (|n.d| < 1e-12) or when
/// the intersection lies behind the ray origin.
Result<Vector3> IntersectRayPlane(const Ray& ray, const Plane& plane);

}  // namespace spatialcot
