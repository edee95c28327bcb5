#include "dem_reference/plane_wall.hpp"

namespace nvs::dem {

std::vector<PlaneWall> box_walls(const Vec3& lower, const Vec3& upper, bool open_top, const SinusoidalMotion& motion) {
  std::vector<PlaneWall> walls{
      {lower, {1, 0, 0}, motion, "box x-"}, {upper, {-1, 0, 0}, motion, "box x+"},
      {lower, {0, 1, 0}, motion, "box y-"}, {upper, {0, -1, 0}, motion, "box y+"},
      {lower, {0, 0, 1}, motion, "box z-"}};
  if (!open_top) walls.push_back({upper, {0, 0, -1}, motion, "box z+"});
  return walls;
}

}  // namespace nvs::dem
