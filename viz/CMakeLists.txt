# Module viz: headless rendering of figures and videos (EGL, OpenGL, OpenCV, Graphviz, assimp private).
# Built only with FERRY_WITH_RENDERING. One source per line.
ferry_add_module(viz
  SOURCES
    camera.cc
    image.cc
    meshes.cc
    renderer.cc
    internal/cv_image.cc
    internal/egl_context.cc
    internal/overlay.cc
  PUBLIC_DEPS
    ferry::common
    ferry::geometry
    Eigen3::Eigen
  PRIVATE_DEPS
    OpenGL::OpenGL
    OpenGL::EGL
    opencv_core
    opencv_imgproc
    opencv_imgcodecs
    opencv_videoio
    PkgConfig::GVC
    assimp::assimp
)
