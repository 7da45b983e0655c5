# control/: Eigen and the standard library only. What a controller on a real arm would have.
file(GLOB FORCELAB_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(forcelab_control STATIC ${FORCELAB_CONTROL_SOURCES})
target_include_directories(forcelab_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(forcelab_control PUBLIC Eigen3::Eigen)
