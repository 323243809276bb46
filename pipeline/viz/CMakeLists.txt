rs_library(rs_viz SOURCES png.cc plot.cc DEPS rs_io rs_opencv ZLIB::ZLIB)
