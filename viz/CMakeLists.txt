# Module viz: headless rendering of figures and videos (EGL, OpenGL, OpenCV, Graphviz, assimp private).
# Built only with FERRY_WITH_RENDERING. One source per line.
# FFmpeg's libraries encode the videos (viz/video.cc); Debian's libopencv-dev already depends on them.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
ferry_add_module(viz
  SOURCES
    camera.cc
    clearance.cc
    figures.cc
    image.cc
    meshes.cc
    renderer.cc
    scenario_scene.cc
    timeseries.cc
    ts_graph.cc
    video.cc
    internal/cv_image.cc
    internal/egl_context.cc
    internal/overlay.cc
  PUBLIC_DEPS
    ferry::common
    ferry::geometry
    ferry::scenario
    Eigen3::Eigen
  PRIVATE_DEPS
    ferry::ltl
    OpenGL::OpenGL
    OpenGL::EGL
    opencv_core
    opencv_imgproc
    opencv_imgcodecs
    opencv_videoio
    PkgConfig::GVC
    PkgConfig::LIBAV
    assimp::assimp
)
