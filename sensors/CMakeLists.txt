# Sensor plugins.
add_subdirectory(depth_camera)
