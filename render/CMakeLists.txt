# Off-screen rendering: GL context (OSMesa), glTF mesh, beacon lights, sky, sensor model.
# libOSMesa is opened at run time (render/gl_context.cc) and GL functions are loaded through the
# current context, so no binary links libGL or libOSMesa directly.

file(GLOB MVRP_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(mvrp_render ${MVRP_RENDER_SOURCES})
target_include_directories(mvrp_render PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS}
                           PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(mvrp_render PUBLIC Eigen3::Eigen ${OpenCV_LIBS} mvrp_util
                      PRIVATE glm::glm TinyGLTF::TinyGLTF ${CMAKE_DL_LIBS} mvrp_warnings)
