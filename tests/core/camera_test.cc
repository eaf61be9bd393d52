#include "spatialcot/core/camera.h"

#include <gtest/gtest.h>

#include "spatialcot/core/random.h"

namespace spatialcot {
namespace {

PinholeCamera ObliqueCamera() {
  return PinholeCamera::LookAt(CameraIntrinsics::FromFieldOfView(640, 480, 1.0), {0.1, -0.9, 0.8},
                               {0.0, 0.05, 0.0});
}

TEST(CameraTest, PixelNormalizedRoundTrip) {
  const PinholeCamera camera = ObliqueCamera();
  const Vector2 uv(123.25, 401.5);
  const Vector2 xy = camera.PixelToNormalized(uv);
  EXPECT_NEAR(xy.x(), 123.25 / 640.0, 1e-15);
  EXPECT_NEAR(xy.y(), 401.5 / 480.0, 1e-15);
  EXPECT_TRUE((camera.NormalizedToPixel(xy) - uv).norm() < 1e-12);
}

TEST(CameraTest, OriginIsTopLeftXRightYDown) {
  const PinholeCamera camera = ObliqueCamera();
  const Plane table = Plane::FromPointNormal({0, 0, 0}, {0, 0, 1});
  // Image bottom is closer to the camera (smaller y in the world); image right is +x.
  const Vector3 bottom = *camera.NormalizedToPlane({0.5, 0.9}, table);
  const Vector3 top = *camera.NormalizedToPlane({0.5, 0.1}, table);
  EXPECT_LT(bottom.y(), top.y());
  const Vector3 right = *camera.NormalizedToPlane({0.9, 0.5}, table);
  const Vector3 left = *camera.NormalizedToPlane({0.1, 0.5}, table);
  EXPECT_GT(right.x(), left.x());
}

TEST(CameraTest, ImagePlaneImageRoundTripWithin1e9) {
  const PinholeCamera camera = ObliqueCamera();
  const Plane table = Plane::FromPointNormal({0, 0, 0.02}, {0, 0, 1});
  RandomGenerator rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Vector2 xy(rng.Uniform(), rng.Uniform());
    const Result<Vector3> p = camera.NormalizedToPlane(xy, table);
    ASSERT_TRUE(p.ok()) << p.status();
    EXPECT_NEAR(table.SignedDistance(*p), 0.0, 1e-12);
    const Result<Vector2> back = camera.ProjectToNormalized(*p);
    ASSERT_TRUE(back.ok());
    EXPECT_LT((*back - xy).norm(), 1e-9) << "at " << xy.transpose();
  }
}

TEST(CameraTest, TiltedPlaneRoundTrip) {
  const PinholeCamera camera = ObliqueCamera();
  const Plane plane = Plane::FromPointNormal({0, 0.5, 0.1}, {0.2, -0.3, 1.0});
  for (double x = 0.05; x < 1.0; x += 0.1) {
    for (double y = 0.05; y < 1.0; y += 0.1) {
      const Result<Vector3> p = camera.NormalizedToPlane({x, y}, plane);
      ASSERT_TRUE(p.ok()) << p.status();
      EXPECT_LT((*camera.ProjectToNormalized(*p) - Vector2(x, y)).norm(), 1e-9);
    }
  }
}

TEST(CameraTest, PointBehindCameraIsAnError) {
  const PinholeCamera camera = ObliqueCamera();
  const Vector3 behind = camera.X_WC() * Vector3(0.0, 0.0, -1.0);
  const Result<Vector2> r = camera.ProjectToNormalized(behind);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
  EXPECT_NE(r.status().message().find("behind the camera"), std::string::npos);
  // A point exactly in the camera's own plane is an error too.
  EXPECT_FALSE(camera.ProjectToNormalized(camera.X_WC() * Vector3(1.0, 0.0, 0.0)).ok());
}

TEST(CameraTest, RayParallelToPlaneIsAnError) {
  // A camera looking horizontally along +y: the image row through the principal point is parallel
  // to the floor.
  const PinholeCamera camera = PinholeCamera::LookAt(CameraIntrinsics{}, {0, 0, 1}, {0, 1, 1});
  const Plane floor = Plane::FromPointNormal({0, 0, 0}, {0, 0, 1});
  const Result<Vector3> r = camera.NormalizedToPlane({0.5, 0.5}, floor);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("parallel"), std::string::npos);
  // Above the horizon the floor is behind the camera along the ray.
  const Result<Vector3> sky = camera.NormalizedToPlane({0.5, 0.1}, floor);
  ASSERT_FALSE(sky.ok());
  EXPECT_NE(sky.status().message().find("behind"), std::string::npos);
  // Below the horizon the floor is hit.
  EXPECT_TRUE(camera.NormalizedToPlane({0.5, 0.9}, floor).ok());
}

TEST(CameraTest, NonFiniteCoordinateIsAnError) {
  const PinholeCamera camera = ObliqueCamera();
  const Plane table = Plane::FromPointNormal({0, 0, 0}, {0, 0, 1});
  EXPECT_FALSE(camera.NormalizedToPlane({std::nan(""), 0.5}, table).ok());
}

TEST(CameraTest, BadIntrinsicsThrow) {
  CameraIntrinsics k;
  k.fx_px = -1.0;
  EXPECT_THROW(PinholeCamera(k, Isometry3::Identity()), std::invalid_argument);
  EXPECT_THROW(CameraIntrinsics::FromFieldOfView(640, 480, 0.0), std::invalid_argument);
  EXPECT_THROW(PinholeCamera::LookAt(CameraIntrinsics{}, {0, 0, 1}, {0, 0, 0}),
               std::invalid_argument);
  EXPECT_THROW(Plane::FromPointNormal({0, 0, 0}, {0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot
