#include "spatialcot/core/camera.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace spatialcot {

CameraIntrinsics CameraIntrinsics::FromFieldOfView(int width_px, int height_px, double hfov_rad) {
  if (!(hfov_rad > 0.0 && hfov_rad < M_PI)) {
    throw std::invalid_argument("CameraIntrinsics::FromFieldOfView: hfov_rad must be in (0, pi)");
  }
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = k.fy_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  k.cx_px = 0.5 * width_px;
  k.cy_px = 0.5 * height_px;
  k.Validate();
  return k;
}

void CameraIntrinsics::Validate() const {
  std::ostringstream err;
  if (width_px <= 0 || height_px <= 0)
    err << "image size must be positive (got " << width_px << "x" << height_px << "); ";
  if (!(fx_px > 0.0) || !(fy_px > 0.0) || !std::isfinite(fx_px) || !std::isfinite(fy_px))
    err << "focal lengths must be positive and finite; ";
  if (!std::isfinite(cx_px) || !std::isfinite(cy_px)) err << "principal point must be finite; ";
  if (!err.str().empty()) throw std::invalid_argument("CameraIntrinsics: " + err.str());
}

PinholeCamera::PinholeCamera(const CameraIntrinsics& intrinsics, const Isometry3& X_WC)
    : intrinsics_(intrinsics), X_WC_(X_WC) {
  intrinsics_.Validate();
}

PinholeCamera PinholeCamera::LookAt(const CameraIntrinsics& intrinsics, const Vector3& p_WC,
                                    const Vector3& p_WT, const Vector3& up_W) {
  const Vector3 z = p_WT - p_WC;
  if (z.norm() < 1e-12)
    throw std::invalid_argument("PinholeCamera::LookAt: camera and target coincide");
  const Vector3 z_C = z.normalized();
  const Vector3 x = z_C.cross(up_W);
  if (x.norm() < 1e-9)
    throw std::invalid_argument("PinholeCamera::LookAt: view direction is parallel to up");
  const Vector3 x_C = x.normalized();  // image right
  const Vector3 y_C = z_C.cross(x_C);  // image down
  Isometry3 X_WC = Isometry3::Identity();
  X_WC.linear().col(0) = x_C;
  X_WC.linear().col(1) = y_C;
  X_WC.linear().col(2) = z_C;
  X_WC.translation() = p_WC;
  return PinholeCamera(intrinsics, X_WC);
}

Vector2 PinholeCamera::PixelToNormalized(const Vector2& uv) const {
  return {uv.x() / intrinsics_.width_px, uv.y() / intrinsics_.height_px};
}

Vector2 PinholeCamera::NormalizedToPixel(const Vector2& xy) const {
  return {xy.x() * intrinsics_.width_px, xy.y() * intrinsics_.height_px};
}

bool PinholeCamera::InImage(const Vector2& xy) {
  return xy.x() >= 0.0 && xy.x() <= 1.0 && xy.y() >= 0.0 && xy.y() <= 1.0;
}

Ray PinholeCamera::RayThroughPixel(const Vector2& uv) const {
  const Vector3 d_C((uv.x() - intrinsics_.cx_px) / intrinsics_.fx_px,
                    (uv.y() - intrinsics_.cy_px) / intrinsics_.fy_px, 1.0);
  Ray ray;
  ray.origin = X_WC_.translation();
  ray.direction = (X_WC_.linear() * d_C).normalized();
  return ray;
}

Ray PinholeCamera::RayThroughNormalized(const Vector2& xy) const {
  return RayThroughPixel(NormalizedToPixel(xy));
}

double PinholeCamera::Depth(const Vector3& p_W) const { return (X_WC_.inverse() * p_W).z(); }

Result<Vector2> PinholeCamera::ProjectToPixel(const Vector3& p_W) const {
  const Vector3 p_C = X_WC_.inverse() * p_W;
  if (!(p_C.z() > 1e-9)) {
    std::ostringstream msg;
    msg << "point (" << p_W.x() << ", " << p_W.y() << ", " << p_W.z()
        << ") is behind the camera (depth " << p_C.z() << " m)";
    return OutOfRangeError(msg.str());
  }
  return Vector2(intrinsics_.fx_px * p_C.x() / p_C.z() + intrinsics_.cx_px,
                 intrinsics_.fy_px * p_C.y() / p_C.z() + intrinsics_.cy_px);
}

Result<Vector2> PinholeCamera::ProjectToNormalized(const Vector3& p_W) const {
  SPATIALCOT_ASSIGN_OR_RETURN(const Vector2 uv, ProjectToPixel(p_W));
  return PixelToNormalized(uv);
}

Result<Vector3> PinholeCamera::NormalizedToPlane(const Vector2& xy, const Plane& plane_W) const {
  if (!std::isfinite(xy.x()) || !std::isfinite(xy.y())) {
    return InvalidArgumentError("image coordinate is not finite");
  }
  return IntersectRayPlane(RayThroughNormalized(xy), plane_W);
}

Result<Vector3> IntersectRayPlane(const Ray& ray, const Plane& plane) {
  const double denom = plane.normal.dot(ray.direction);
  if (std::abs(denom) < 1e-12) {
    return OutOfRangeError("the ray is parallel to the plane; it never meets it");
  }
  const double t = -plane.SignedDistance(ray.origin) / denom;
  if (t < 0.0) return OutOfRangeError("the plane is behind the ray origin (camera) along this ray");
  return Vector3(ray.origin + t * ray.direction);
}

}  // namespace spatialcot
