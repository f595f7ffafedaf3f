#include "insd/navmath/wgs84.hpp"

#include <gtest/gtest.h>

#include "insd/navmath/angles.hpp"

using namespace insd::navmath;
using namespace insd::navmath::wgs84;

TEST(Wgs84, EcefRoundTrip) {
  for (double lat : {-89.9, -32.8, 0.0, 45.0, 89.99})
    for (double alt : {-100.0, 0.0, 700.0, 10000.0}) {
      const Geodetic g{deg_to_rad(lat), deg_to_rad(-68.8), alt};
      const Geodetic back = geodetic_from_ecef(ecef_from_geodetic(g));
      EXPECT_NEAR(back.lat_rad, g.lat_rad, 1e-10);
      EXPECT_NEAR(back.lon_rad, g.lon_rad, 1e-12);
      EXPECT_NEAR(back.alt_m, g.alt_m, 1e-4);
    }
}

TEST(Wgs84, NedOffsetMatchesRadiiOfCurvature) {
  const Geodetic o{deg_to_rad(32.0), deg_to_rad(120.0), 0.0};
  const double dlat = 1e-5, dlon = 1e-5;
  const Eigen::Vector3d n = ned_from_geodetic(o, {o.lat_rad + dlat, o.lon_rad + dlon, 0.0});
  EXPECT_NEAR(n.x(), meridian_radius_m(o.lat_rad) * dlat, 1e-3);
  EXPECT_NEAR(n.y(), transverse_radius_m(o.lat_rad) * std::cos(o.lat_rad) * dlon, 1e-3);
  const Geodetic back = geodetic_from_ned(o, Eigen::Vector3d(1234.5, -678.9, -42.0));
  EXPECT_LT((ned_from_geodetic(o, back) - Eigen::Vector3d(1234.5, -678.9, -42.0)).norm(), 1e-6);
}

TEST(Wgs84, NormalGravityAtEquatorAndPole) {
  EXPECT_NEAR(normal_gravity_m_s2(0.0, 0.0), 9.7803253359, 1e-9);
  EXPECT_NEAR(normal_gravity_m_s2(deg_to_rad(90.0), 0.0), 9.8321849378, 1e-6);
  EXPECT_NEAR(normal_gravity_m_s2(0.0, 1000.0), 9.7803253359 - 3.086e-3, 2e-5);
}
