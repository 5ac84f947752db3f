seampath_test(raycast_test LABEL unit SOURCES ray_scene_test.cpp closest_point_test.cpp DEPS seampath_raycast)
