# Module viz: headless rendering of figures and videos (EGL, OpenGL, OpenCV, Graphviz, assimp private).
# Built only with FERRY_WITH_RENDERING. One source per line.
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
    internal/signature.cc
  PUBLIC_DEPS
    ferry::common
    ferry::geometry
    ferry::scenario
    ferry::ltl
    Eigen3::Eigen
  PRIVATE_DEPS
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
# Graphviz's C headers declare global names such as `path` and `box`: its one user stays out of the
# unity build's combined files, so that they do not shadow the names of viz's other sources.
set_source_files_properties(ts_graph.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
