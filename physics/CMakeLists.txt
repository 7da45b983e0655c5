# physics/: the plant, in Bullet (float64). Sees control/'s plain data types only.
file(GLOB FORCELAB_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(forcelab_physics STATIC ${FORCELAB_PHYSICS_SOURCES})
target_include_directories(forcelab_physics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(forcelab_physics PUBLIC forcelab_control PkgConfig::BULLET)
