#include "sss/geo/local_frame.h"

#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

namespace sss::geo {
namespace {

constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kDegToRad = std::numbers::pi / 180.0;

GeodeticOrigin Origin(double latitude_deg, double longitude_deg, double height_m = 0.0) {
  GeodeticOrigin origin;
  origin.latitude_deg = latitude_deg;
  origin.longitude_deg = longitude_deg;
  origin.height_m = height_m;
  return origin;
}

// Longitude difference wrapped to (-180, 180], deg.
double LongitudeDifference(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

TEST(LocalFrameTest, OriginMapsToZero) {
  const LocalFrame frame(Origin(48.4455, -68.828, 12.5));
  const Eigen::Vector3d world = frame.ToWorld(48.4455, -68.828, 12.5);
  EXPECT_NEAR(world.norm(), 0.0, 1e-9);
}

TEST(LocalFrameTest, RoundTripsAtSeveralOrigins) {
  const std::vector<GeodeticOrigin> origins = {
      Origin(48.4455, -68.828, 0.0),  // the Scotsman wreck site
      Origin(58.25, 11.45, 30.0),     // Skagerrak
      Origin(-33.9, 18.4, -5.0),      // southern hemisphere (Cape Town)
      Origin(-45.0, 179.95, 0.0),     // near the antimeridian, south
      Origin(10.0, -179.97, 0.0),     // near the antimeridian, west side
      Origin(0.0, 0.0, 0.0),          // equator, Greenwich
  };
  for (const GeodeticOrigin& origin : origins) {
    SCOPED_TRACE(testing::Message() << origin.latitude_deg << ", " << origin.longitude_deg);
    const LocalFrame frame(origin);
    for (double dlat : {-0.05, 0.0, 0.03}) {
      for (double dlon : {-0.08, 0.0, 0.06}) {
        for (double height : {-40.0, 0.0, 15.0}) {
          const double lat = origin.latitude_deg + dlat;
          double lon = origin.longitude_deg + dlon;
          if (lon > 180.0) lon -= 360.0;
          if (lon < -180.0) lon += 360.0;
          const Eigen::Vector3d world = frame.ToWorld(lat, lon, height);
          EXPECT_LT(world.head<2>().norm(), 20e3);  // crossing the antimeridian stays local
          EXPECT_NEAR(world.z(), origin.height_m - height, 1e-9);
          const GeodeticOrigin back = frame.ToGeodetic(world);
          EXPECT_NEAR(back.latitude_deg, lat, 1e-9);
          EXPECT_NEAR(LongitudeDifference(back.longitude_deg, lon), 0.0, 1e-9);
          EXPECT_NEAR(back.height_m, height, 1e-6);
          // And world -> geodetic -> world.
          EXPECT_NEAR(
              (frame.ToWorld(back.latitude_deg, back.longitude_deg, back.height_m) - world).norm(),
              0.0, 1e-6);
        }
      }
    }
  }
}

TEST(LocalFrameTest, WorldAxesAreNorthEastDown) {
  const LocalFrame frame(Origin(45.0, 7.0));
  const Eigen::Vector3d north = frame.ToWorld(45.0 + 1.0 / 60.0, 7.0, 0.0);
  // One arc-minute of WGS84 meridian arc at 45 deg: M * pi / 10800 = 1852.25 m.
  EXPECT_NEAR(north.x(), 1852.2, 0.5);
  EXPECT_NEAR(north.y(), 0.0, 1e-6);
  const Eigen::Vector3d east = frame.ToWorld(45.0, 7.01, 0.0);
  EXPECT_GT(east.y(), 700.0);
  EXPECT_NEAR(east.x(), 0.0, 0.1);  // a parallel curves slightly south of the grid line
  EXPECT_NEAR(frame.ToWorld(45.0, 7.0, -10.0).z(), 10.0, 1e-9);  // below the ellipsoid: z > 0
}

TEST(LocalFrameTest, EastOffsetMatchesPrimeVerticalRadius) {
  for (double lat : {-60.0, 0.0, 45.0, 70.0}) {
    const LocalFrame frame(Origin(lat, -20.0));
    const GeodeticOrigin p = frame.ToGeodetic(Eigen::Vector3d(0.0, 1000.0, 0.0));
    const double e2 = kWgs84F * (2.0 - kWgs84F);
    const double s = std::sin(lat * kDegToRad);
    const double n = kWgs84A / std::sqrt(1.0 - e2 * s * s);
    const double expected_deg = 1000.0 / (n * std::cos(lat * kDegToRad)) / kDegToRad;
    EXPECT_NEAR((p.longitude_deg + 20.0) / expected_deg, 1.0, 1e-3) << lat;
  }
}

TEST(LocalFrameTest, CrsWktIsAcceptedByGdal) {
  const LocalFrame frame(Origin(-33.9, 18.4));
  const std::string wkt = frame.CrsWkt();
  ASSERT_FALSE(wkt.empty());
  OGRSpatialReference srs;
  ASSERT_EQ(srs.importFromWkt(wkt.c_str()), OGRERR_NONE);
  EXPECT_TRUE(srs.IsProjected());
  EXPECT_NEAR(srs.GetProjParm(SRS_PP_LATITUDE_OF_ORIGIN), -33.9, 1e-12);
  EXPECT_NEAR(srs.GetProjParm(SRS_PP_CENTRAL_MERIDIAN), 18.4, 1e-12);
  EXPECT_NEAR(srs.GetProjParm(SRS_PP_SCALE_FACTOR), 1.0, 1e-15);
  EXPECT_NEAR(srs.GetSemiMajor(), kWgs84A, 1e-6);
  // The same CRS as the proj string (the datum adds no shift: same ellipsoid).
  OGRSpatialReference from_proj;
  ASSERT_EQ(from_proj.importFromProj4((frame.ProjString() + " +datum=WGS84 +units=m").c_str()),
            OGRERR_NONE);
  EXPECT_TRUE(srs.IsSame(&from_proj));
}

TEST(LocalFrameTest, ProjStringStatesTheDefinition) {
  const LocalFrame frame(Origin(48.4455, -68.828));
  EXPECT_EQ(frame.ProjString(),
            "+proj=tmerc +lat_0=48.4455 +lon_0=-68.828 +k=1 +x_0=0 +y_0=0 +ellps=WGS84");
}

TEST(LocalFrameTest, IsMovable) {
  LocalFrame a(Origin(10.0, 20.0));
  LocalFrame b = std::move(a);
  EXPECT_NEAR(b.ToWorld(10.0, 20.0, 0.0).norm(), 0.0, 1e-9);
  LocalFrame c(Origin(0.0, 0.0));
  c = std::move(b);
  EXPECT_DOUBLE_EQ(c.origin().latitude_deg, 10.0);
}

TEST(LocalFrameTest, RejectsInvalidInput) {
  EXPECT_THROW(LocalFrame(Origin(90.5, 0.0)), std::invalid_argument);
  EXPECT_THROW(LocalFrame(Origin(0.0, -180.5)), std::invalid_argument);
  EXPECT_THROW(LocalFrame(Origin(NAN, 0.0)), std::invalid_argument);
  EXPECT_THROW(LocalFrame(Origin(0.0, 0.0, INFINITY)), std::invalid_argument);
  const LocalFrame frame(Origin(0.0, 0.0));
  EXPECT_THROW(frame.ToWorld(91.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(frame.ToGeodetic(Eigen::Vector3d(NAN, 0.0, 0.0)), std::invalid_argument);
}

TEST(UtmEpsgTest, ZonesAndHemispheres) {
  EXPECT_EQ(UtmEpsg(58.25, 11.45), 32632);
  EXPECT_EQ(UtmEpsg(-33.9, 18.4), 32734);
  EXPECT_EQ(UtmEpsg(48.4455, -68.828), 32619);
  EXPECT_EQ(UtmEpsg(0.0, -180.0), 32601);
  EXPECT_EQ(UtmEpsg(-0.1, 180.0), 32760);
  EXPECT_EQ(UtmEpsg(60.0, 5.0), 32632);   // southern Norway exception (31 otherwise)
  EXPECT_EQ(UtmEpsg(78.0, 15.0), 32633);  // Svalbard
  EXPECT_THROW(UtmEpsg(95.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace sss::geo
