# Third-party packages, all from Debian (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL 1.12 REQUIRED COMPONENTS common io search kdtree surface features sample_consensus segmentation registration)
find_package(CGAL REQUIRED)
find_package(mujoco REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Threads REQUIRED)
# The two-machine link (dds/): Eclipse Cyclone DDS, the C API and idlc (Debian's cyclonedds-dev, -tools).
find_package(CycloneDDS 0.10 REQUIRED)
# MuJoCo's renderer offscreen without a display (sim/scene_snapshot.cpp); Debian's libosmesa6-dev.
find_library(SONOPATH_OSMESA_LIBRARY OSMesa REQUIRED)
find_path(SONOPATH_OSMESA_INCLUDE GL/osmesa.h REQUIRED)
# k4arecorder .mkv files (perception_io/src/mkv_recording.cpp): FFmpeg's demuxer, Debian's libavformat-dev.
# Plain library paths, not pkg-config imported targets: the static libraries' export must not name them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SONOPATH_FFMPEG REQUIRED libavformat libavcodec libavutil)
