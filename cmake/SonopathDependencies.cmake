# Third-party packages, all from Debian (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL 1.12 REQUIRED COMPONENTS common io search kdtree surface)
find_package(CGAL REQUIRED)
find_package(mujoco REQUIRED)
find_package(Threads REQUIRED)
