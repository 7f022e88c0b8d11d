# Helpers every library may use and that use nothing of ours: staged output and interrupts
# (output.h), printf into strings (format.h), bounded input files (input_file.h), text and number
# parsing (text.h), declared option tables (options.h), image headers (image_header.h).
add_library(mvrp_util output.cc text.cc options.cc image_header.cc)
target_include_directories(mvrp_util PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mvrp_util PUBLIC opencv_core opencv_imgcodecs PRIVATE mvrp_warnings)
