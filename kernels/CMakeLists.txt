# The algorithm (no SystemC): what is computed.
file(GLOB PLENSIM_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plensim_kernels STATIC ${PLENSIM_KERNEL_SOURCES})
target_link_libraries(plensim_kernels PUBLIC plensim_flags yaml-cpp nlohmann_json::nlohmann_json
                      tinyxml2::tinyxml2 TIFF::TIFF opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
target_include_directories(plensim_kernels SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
add_dependencies(plensim_kernels plensim_source_fingerprint)   # functional_cache.cpp includes it
